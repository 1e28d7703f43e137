# set: robot.free_hand=off
# expect: --set:1:17: robot.free_hand: 'off' is a YAML 1.1 boolean: write true or false, or quote it ("off") if you mean text
name: set_yaml11
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
