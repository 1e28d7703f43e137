# expect: 8:9: robot.mass: unknown key 'mass' (did you mean 'mass_scale'?)
name: unknown_nested_key
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
robot: {mass: 1.0}
