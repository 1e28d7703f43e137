# expect: 8:20: coefficients.t3: timing coefficient 't3' must be above 0 (Eq. 2), got -0.5
name: timing_not_positive
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
coefficients: {t3: -0.5}
