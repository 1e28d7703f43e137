# yaml-language-server: $schema=../schemas/behaviour.schema.json
# Side-hand brachiation: the over-hand tree with two local behaviours redesigned, as in the
# paper. Times in s (from the coordinator's start), angles in rad.
extends: overhand.yaml
name: sidehand
description: >
  Over-hand's swing, leg stretch and body lift, with body rotation 2 turning the body about
  70 degrees sideways to the direction of travel about the supporting arm, and arm reaching
  raising the free arm beside the body, turning the hand back square to the bar.

coordinators:
  locomotion:
    behaviours:
      body rotation 2:      # k = 4: turn the body sideways, free shoulder leading
        group: supporting yaw
        amplitude: [r4]
        timing: t4
        onset: 0.64
        knots:
          - {t: 0.0, yaw: 0.0}
          - {t: 0.64, yaw: 0.566}
          - {t: 1.28, yaw: 0.467}
          - {t: 2.0, yaw: 0.0}
      arm reaching:         # k = 6: raise the free arm beside the body, hand square to the bar
        group: free arm
        amplitude: [r6]
        timing: t6
        knots:
          - {t: 0.0, shoulder_pitch: 0.0, shoulder_roll: 0.0, shoulder_yaw: 0.0, elbow: 0.0}
          - {t: 0.64, shoulder_pitch: -0.153, shoulder_roll: -0.018, shoulder_yaw: -0.03, elbow: 0.39}
          - {t: 1.28, shoulder_pitch: 0.338, shoulder_roll: 0.133, shoulder_yaw: -0.931, elbow: -0.011}
          - {t: 2.0, shoulder_pitch: 0.0, shoulder_roll: 0.0, shoulder_yaw: 0.0, elbow: 0.0}
