# expect: 8:7: coefficients.r3: the learned coefficient 'r3' starts at 3, outside learning.bounds [1.5, 2.5]
# expect: 11:11: learning.bounds: the learned coefficient 'r4' starts at 1 (no initial value: 1), outside learning.bounds [1.5, 2.5]
name: coefficient_outside_bounds
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
coefficients:
  r3: 3.0        # a learner would start from the bound, not from here
learning:
  coefficients: [r3, r4]
  bounds: [1.5, 2.5]  # and r4 starts at 1
