# expect: 8:14: learning.max_steps: must be a whole number, got 10.0
name: yaml11_exponent
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
  max_steps: 1e1
