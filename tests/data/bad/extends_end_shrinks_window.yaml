# expect: 6:6: end: onset 0.98 s lies outside the window of coordinator 'locomotion' (0.0124 to 0.608 s from its start): Eq. 2 would clamp it; set `onset:` inside (the behaviour inherited from {root}/behaviours/overhand.yaml:86)
# expect: 6:6: end: onset 0.64 s lies outside the window of coordinator 'locomotion' (0.0124 to 0.608 s from its start): Eq. 2 would clamp it; set `onset:` inside (the behaviour inherited from {root}/behaviours/overhand.yaml:98)
# expect: 6:6: end: the default onset (the knots' middle) 1 s lies outside the window of coordinator 'locomotion' (0.0124 to 0.608 s from its start): Eq. 2 would clamp it; set `onset:` inside (the behaviour inherited from {root}/behaviours/overhand.yaml:107)
# expect: 6:6: end: the default onset (the knots' middle) 1 s lies outside the window of coordinator 'locomotion' (0.0124 to 0.608 s from its start): Eq. 2 would clamp it; set `onset:` inside (the behaviour inherited from {root}/behaviours/overhand.yaml:116)
extends: ../../../behaviours/overhand.yaml
end: 5.5   # the inherited onsets of the locomotion no longer fit its window
