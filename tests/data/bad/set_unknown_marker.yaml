# set: indices.d_hand.of=hand_x
# expect: --set:1:19: indices.d_hand.of: unknown marker 'hand_x' (did you mean 'hand_r'?): use a robot marker, 'cog' or 'com'
name: set_unknown_marker
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
