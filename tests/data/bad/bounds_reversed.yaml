# expect: 8:11: learning.bounds: low must be below high, got [2, 0.5]
name: bounds_reversed
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
  bounds: [2, 0.5]
