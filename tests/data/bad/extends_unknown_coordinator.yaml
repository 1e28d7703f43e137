# expect: 4:3: coordinators.locomoton: no coordinator 'locomoton' in ../../../behaviours/overhand.yaml to redefine (did you mean 'locomotion'?); to add one, give it 'new: true'
extends: ../../../behaviours/overhand.yaml
coordinators:
  locomoton:
    start: 4.5
