# yaml-language-server: $schema=../schemas/behaviour.schema.json
# Side-hand brachiation: the over-hand tree with two local behaviours redesigned, as in the
# paper. Times in s (from the coordinator's start), angles in rad.
extends: overhand.yaml
name: sidehand
description: >
  Over-hand's swing, leg stretch and body lift, with body rotation 2 turning the body sideways
  about the supporting arm, free shoulder leading, and arm reaching raising the free arm beside
  the body, turning the hand back square to the bar.

coordinators:
  locomotion:
    behaviours:
      body rotation 2:      # k = 4: turn the body sideways, free shoulder leading
        group: supporting yaw
        amplitude: [r4]
        timing: t4
        onset: 1.00
        knots:
          - {t: 0.00, yaw: 0.000}
          - {t: 0.251, yaw: 0.182}
          - {t: 0.60, yaw: 0.121}
          - {t: 1.156, yaw: 0.708}
          - {t: 2.00, yaw: 0.000}
      arm reaching:         # k = 6: raise the free arm beside the body, hand square to the bar
        group: free arm
        amplitude: [r6]
        timing: t6
        knots:
          - {t: 0.00, shoulder_pitch: 0.000, shoulder_roll: 0.000, shoulder_yaw: 0.000, elbow: 0.000}
          - {t: 0.417, shoulder_pitch: 0.253, shoulder_roll: 0.058, shoulder_yaw: 0.164, elbow: 0.034}
          - {t: 0.939, shoulder_pitch: -0.257, shoulder_roll: 0.055, shoulder_yaw: -0.811, elbow: 0.309}
          - {t: 1.423, shoulder_pitch: -0.140, shoulder_roll: 0.051, shoulder_yaw: -0.283, elbow: 0.034}
          - {t: 2.00, shoulder_pitch: 0.000, shoulder_roll: 0.000, shoulder_yaw: 0.000, elbow: 0.000}
