# yaml-language-server: $schema=../schemas/behaviour.schema.json
# Over-hand brachiation with each arm's shoulder roll a behaviour of its own: the same motion
# as overhand.yaml (at r7 = r8 = 1 the set-points are the same to the bit), with two more
# coefficients that scale the rolls alone: r7 the free arm's, r8 the supporting arm's. Times
# in s (knot times from the coordinator's start), angles in rad.
extends: overhand.yaml
name: overhand_roll
description: >
  Over-hand brachiation (overhand.yaml) with arm reaching's shoulder roll split off as arm
  roll and body lift's as body roll, so that a move can learn how far each arm rolls (the
  hand's and the body's place along the bars) apart from how far it reaches and lifts.

joint_groups:
  free arm:                 # shoulder pitch, yaw and elbow of the free (left) arm
    shoulder_pitch: [shoulder_pitch_l]
    shoulder_yaw: [shoulder_yaw_l]
    elbow: [elbow_l]
  free arm roll:            # ... and its shoulder roll
    shoulder_roll: [shoulder_roll_l]
  supporting arm:           # shoulder pitch and elbow of the supporting (right) arm
    shoulder_pitch: [shoulder_pitch_r]
    elbow: [elbow_r]
  supporting arm roll:      # ... and its shoulder roll
    shoulder_roll: [shoulder_roll_r]

coordinators:
  locomotion:
    behaviours:
      body lift:            # k = 5: overhand.yaml's, its shoulder roll in body roll
        group: supporting arm
        amplitude: [r5]
        timing: t5
        knots:
          - {t: 0.00, shoulder_pitch: 0.000, elbow: 0.000}
          - {t: 0.64, shoulder_pitch: -0.193, elbow: 0.149}
          - {t: 1.28, shoulder_pitch: -0.435, elbow: 0.439}
          - {t: 2.00, shoulder_pitch: 0.000, elbow: 0.000}
      arm reaching:         # k = 6: overhand.yaml's, its shoulder roll in arm roll
        group: free arm
        amplitude: [r6]
        timing: t6
        knots:
          - {t: 0.00, shoulder_pitch: 0.000, shoulder_yaw: 0.000, elbow: 0.000}
          - {t: 0.64, shoulder_pitch: 0.066, shoulder_yaw: 0.000, elbow: 0.216}
          - {t: 1.28, shoulder_pitch: 0.105, shoulder_yaw: 0.000, elbow: 0.090}
          - {t: 2.00, shoulder_pitch: 0.000, shoulder_yaw: 0.000, elbow: 0.000}
      arm roll:             # k = 7: the free arm's roll, scaled by arm reaching's r6 and r7
        new: true
        group: free arm roll
        amplitude: [r6, r7]
        timing: t6
        knots:
          - {t: 0.00, shoulder_roll: 0.000}
          - {t: 0.64, shoulder_roll: 0.122}
          - {t: 1.28, shoulder_roll: -0.024}
          - {t: 2.00, shoulder_roll: 0.000}
      body roll:            # k = 8: the supporting arm's roll, scaled by body lift's r5 and r8
        new: true
        group: supporting arm roll
        amplitude: [r5, r8]
        timing: t5
        knots:
          - {t: 0.00, shoulder_roll: 0.000}
          - {t: 0.64, shoulder_roll: -0.213}
          - {t: 1.28, shoulder_roll: 0.016}
          - {t: 2.00, shoulder_roll: 0.000}
