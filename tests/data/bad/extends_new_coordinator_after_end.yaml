# expect: 6:12: coordinators.after.start: the last coordinator must start before the end (6.88, inherited from {root}/behaviours/overhand.yaml:122)
extends: ../../../behaviours/overhand.yaml
coordinators:
  after:
    new: true
    start: 7.5     # after the inherited end (6.88)
    behaviours:
      hold:
        group: legs
        knots:
          - {t: 0.0, hip_pitch: 0.0, knee: 0.0}
          - {t: 1.0, hip_pitch: 0.0, knee: 0.0}
