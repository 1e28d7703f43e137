# set: learning.bounds.1=wide
# expect: --set:1:19: learning.bounds.1: must be a number, got 'wide'
name: set_pair_item
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
  bounds: [0.25, 2.5]
