# expect: 8:19: ladder.spacing: must be less than or equal to 1, got 3.0
name: out_of_range
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
ladder: {spacing: 3.0}
