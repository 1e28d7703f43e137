# expect: 8:18: ladder.target: bar 5 does not exist (count 3)
name: bar_missing
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
ladder: {target: 5}
