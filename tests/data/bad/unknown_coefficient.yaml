# expect: 8:16: coefficients.r33: no behaviour names coefficient 'r33' (did you mean 'r3'?)
name: unknown_coefficient
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
coefficients: {r33: 1.2}
