# expect: 8:123: coordinators.locomotion.behaviours.body lift.knots.1.elbow: angle 3 rad is outside the range of joint 'elbow_r' [-0.05, 2.5] rad
extends: ../../../behaviours/overhand.yaml
coordinators:
  locomotion:
    behaviours:
      body lift:
        group: supporting arm
        knots: [{t: 0, shoulder_pitch: 0, shoulder_roll: 0, elbow: 0}, {t: 1, shoulder_pitch: 0, shoulder_roll: 0, elbow: 3}]
