# expect: 3:12: behaviour: no such file '{root}/behaviours/nowhere.yaml'
name: missing_behaviour_file
behaviour: ../../../behaviours/nowhere.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]

