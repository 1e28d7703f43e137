# set: robot.mass_scale=true
# expect: --set:1:18: robot.mass_scale: must be a number, got true
name: set_bool_as_number
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
