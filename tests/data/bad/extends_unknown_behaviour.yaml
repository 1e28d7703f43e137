# expect: 6:7: coordinators.locomotion.behaviours.arm reching: no behaviour 'arm reching' in ../../../behaviours/overhand.yaml to redefine (did you mean 'arm reaching'?); to add one, give it 'new: true'
extends: ../../../behaviours/overhand.yaml
coordinators:
  locomotion:
    behaviours:
      arm reching:
        group: free arm
        knots: [{t: 0, shoulder_pitch: 0, shoulder_roll: 0, shoulder_yaw: 0, elbow: 0}, {t: 1, shoulder_pitch: 0.5, shoulder_roll: 0, shoulder_yaw: 0, elbow: 0}]
