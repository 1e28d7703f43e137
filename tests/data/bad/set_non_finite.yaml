# set: tracker.noise=.nan
# expect: --set:1:15: tracker.noise: non-finite number '.nan' is not allowed
name: set_non_finite
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
