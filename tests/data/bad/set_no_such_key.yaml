# set: ladder.spacng=0.45
# expect: --set:1:8: ladder.spacng: no such key 'spacng' in 'ladder' (did you mean 'spacing'?)
name: set_no_such_key
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
