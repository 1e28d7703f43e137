# expect: 8:20: robot.free_hand: must be 'left' or 'right', got 'middle'
name: unknown_literal
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
robot: {free_hand: middle}
