# expect: 5:12: coordinators.preliminary swing.start: coordinators must start in increasing time order (5.0 then 4.88) (the start inherited from {root}/behaviours/overhand.yaml:79)
extends: ../../../behaviours/overhand.yaml
coordinators:
  preliminary swing:
    start: 5.0   # after the inherited locomotion's start
