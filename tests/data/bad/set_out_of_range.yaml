# set: tracker.noise=0.5
# expect: --set:1:15: tracker.noise: must be less than or equal to 0.05, got 0.5
name: set_out_of_range
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
