# expect: 8:1: ladders: unknown key 'ladders' (did you mean 'ladder'?)
name: unknown_key
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
ladders: {spacing: 0.4}
