# set: learning.coefficients.5=r5
# expect: --set:1:23: learning.coefficients.5: no item 5 in 'learning.coefficients' (2 items)
name: set_no_item
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
