# expect: 6:12: coordinators.locomotion.start: onset 2.4 s lies outside the window of coordinator 'preliminary swing' (0.02 to 0.98 s from its start): Eq. 2 would clamp it; set `onset:` inside (the behaviour inherited from {root}/behaviours/overhand.yaml:42)
# expect: 6:12: coordinators.locomotion.start: the default onset (the knots' middle) 2.44 s lies outside the window of coordinator 'preliminary swing' (0.02 to 0.98 s from its start): Eq. 2 would clamp it; set `onset:` inside (the behaviour inherited from {root}/behaviours/overhand.yaml:73)
extends: ../../../behaviours/overhand.yaml
coordinators:
  locomotion:
    start: 1.0   # the preliminary swing's window shrinks to 1 s around its inherited onsets
