# expect: 6:7: coordinators.locomotion.behaviours.body lift: behaviour 'body lift' is already in ../../../behaviours/overhand.yaml: remove 'new: true' to redefine it
extends: ../../../behaviours/overhand.yaml
coordinators:
  locomotion:
    behaviours:
      body lift:
        new: true
        group: supporting arm
        knots: [{t: 0, shoulder_pitch: 0, elbow: 0}, {t: 1, shoulder_pitch: 0, elbow: 0.5}]
