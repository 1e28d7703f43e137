# expect: 7:14: coordinators.locomotion.behaviours.wave.new: must be true or false, got 'yes please'
extends: ../../../behaviours/overhand.yaml
coordinators:
  locomotion:
    behaviours:
      wave:
        new: yes please
