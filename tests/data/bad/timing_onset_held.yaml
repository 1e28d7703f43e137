# expect: 10:7: coefficients.t3: timing coefficient 't3' 2.3 would move its onset past its window's margin, where Eq. 2 holds it: give a value in [0.04082, 2]
# The leg stretch's onset (0.98 s into the 2 s locomotion window) moved 2.3 times as far
# would fall after the window's end: Eq. 2 holds it at the margin, so t3 = 2.3 runs as 2.
name: timing_onset_held
behaviour: ../../../behaviours/overhand.yaml
ladder: {spacing: 0.40, count: 3, start: 0, target: 1}
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.019, tolerance: 0.005}
coefficients:
  t3: 2.3
learning: {coefficients: [r6]}
