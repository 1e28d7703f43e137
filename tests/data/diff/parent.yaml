# A frozen copy of the first over-hand tree: the diff tests' fixed parent, so that redesigning
# behaviours/overhand.yaml does not move their expected changes.
# yaml-language-server: $schema=../../../schemas/behaviour.schema.json
name: overhand
description: >
  Swing under the bar by pumping both legs at the pendulum's frequency (parametric
  excitation), then let go with the free (left) hand at the end of a backswing, lift the body
  with the supporting arm while the legs swing up and the free arm reaches over to the next bar.

# joints not driven by the active coordinator hold these angles (rad); all others 0
posture: {}

# group -> channel -> joints that one spline drives together
joint_groups:
  legs:                     # both legs move together (the paper's assumption 2)
    hip_pitch: [hip_pitch_l, hip_pitch_r]
    knee: [knee_l, knee_r]
  arm yaws:                 # the yaw joints of both arms
    yaw: [shoulder_yaw_l, shoulder_yaw_r]
  supporting yaw:           # the yaw joint of the supporting (right) arm
    yaw: [shoulder_yaw_r]
  supporting arm:           # shoulder and elbow of the supporting arm
    shoulder_pitch: [shoulder_pitch_r]
    elbow: [elbow_r]
  free arm:                 # shoulder and elbow of the free (left) arm
    shoulder_pitch: [shoulder_pitch_l]
    shoulder_roll: [shoulder_roll_l]
    shoulder_yaw: [shoulder_yaw_l]
    elbow: [elbow_l]

coordinators:
  preliminary swing:
    start: 0.0
    behaviours:
      leg swing:            # k = 1: 0.9 rad hip swing at 1.6 s period, ramped in over 1 s
        group: legs
        amplitude: [r1]
        timing: t1
        onset: 2.4
        knots:
          - {t: 0.00, hip_pitch: 0.000, knee: 0.000}
          - {t: 0.20, hip_pitch: 0.127, knee: 0.000}
          - {t: 0.40, hip_pitch: 0.360, knee: 0.000}
          - {t: 0.60, hip_pitch: 0.382, knee: 0.000}
          - {t: 0.80, hip_pitch: 0.000, knee: 0.000}
          - {t: 1.00, hip_pitch: -0.636, knee: 0.509}
          - {t: 1.20, hip_pitch: -0.900, knee: 0.720}
          - {t: 1.40, hip_pitch: -0.636, knee: 0.509}
          - {t: 1.60, hip_pitch: -0.000, knee: 0.000}
          - {t: 1.80, hip_pitch: 0.636, knee: 0.000}
          - {t: 2.00, hip_pitch: 0.900, knee: 0.000}
          - {t: 2.20, hip_pitch: 0.636, knee: 0.000}
          - {t: 2.40, hip_pitch: 0.000, knee: 0.000}
          - {t: 2.60, hip_pitch: -0.636, knee: 0.509}
          - {t: 2.80, hip_pitch: -0.900, knee: 0.720}
          - {t: 3.00, hip_pitch: -0.636, knee: 0.509}
          - {t: 3.20, hip_pitch: -0.000, knee: 0.000}
          - {t: 3.40, hip_pitch: 0.636, knee: 0.000}
          - {t: 3.60, hip_pitch: 0.900, knee: 0.000}
          - {t: 3.80, hip_pitch: 0.636, knee: 0.000}
          - {t: 4.00, hip_pitch: 0.000, knee: 0.000}
          - {t: 4.20, hip_pitch: -0.636, knee: 0.509}
          - {t: 4.40, hip_pitch: -0.900, knee: 0.720}
          - {t: 4.60, hip_pitch: -0.636, knee: 0.509}
          - {t: 4.80, hip_pitch: -0.000, knee: 0.000}
          - {t: 4.88, hip_pitch: 0.278, knee: 0.000}
      body rotation 1:      # k = 2: keeps the body square to the bars while it swings
        group: arm yaws
        amplitude: [r2]
        timing: t2
        knots:
          - {t: 0.0, yaw: 0.0}
          - {t: 4.88, yaw: 0.0}

  locomotion:
    start: 4.88             # end of a backswing: the legs are about to swing forward
    release: free hand
    behaviours:
      leg stretch:          # k = 3: swing both legs up and forward, then stretch them
        group: legs
        amplitude: [r3]
        timing: t3
        onset: 0.64
        knots:
          - {t: 0.0, hip_pitch: 0.278, knee: 0.0}
          - {t: 0.64, hip_pitch: 1.813, knee: 0.0}
          - {t: 1.28, hip_pitch: 0.151, knee: 0.0}
          - {t: 2.0, hip_pitch: 0.278, knee: 0.0}
      body rotation 2:      # k = 4: a short turn about the supporting arm
        group: supporting yaw
        amplitude: [r4]
        timing: t4
        onset: 0.64
        knots:
          - {t: 0.0, yaw: 0.0}
          - {t: 0.64, yaw: 0.229}
          - {t: 1.28, yaw: 0.279}
          - {t: 2.0, yaw: 0.0}
      body lift:            # k = 5: pull up on the supporting arm
        group: supporting arm
        amplitude: [r5]
        timing: t5
        knots:
          - {t: 0.0, shoulder_pitch: 0.0, elbow: 0.0}
          - {t: 0.64, shoulder_pitch: -0.052, elbow: 0.223}
          - {t: 1.28, shoulder_pitch: -0.482, elbow: 1.039}
          - {t: 2.0, shoulder_pitch: 0.0, elbow: 0.0}
      arm reaching:         # k = 6: swing the free arm forward to the next bar
        group: free arm
        amplitude: [r6]
        timing: t6
        knots:
          - {t: 0.0, shoulder_pitch: 0.0, shoulder_roll: 0.0, shoulder_yaw: 0.0, elbow: 0.0}
          - {t: 0.64, shoulder_pitch: 0.093, shoulder_roll: 0.0, shoulder_yaw: 0.0, elbow: 0.479}
          - {t: 1.28, shoulder_pitch: 0.474, shoulder_roll: 0.0, shoulder_yaw: 0.0, elbow: 0.072}
          - {t: 2.0, shoulder_pitch: 0.0, shoulder_roll: 0.0, shoulder_yaw: 0.0, elbow: 0.0}
end: 6.88
