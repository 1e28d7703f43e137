# expect: 8:17: ladder.count: must be a whole number, got 3.0
name: float_as_int
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
ladder: {count: 3.0}
