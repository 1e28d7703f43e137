# set: ladder.spacing.x=1
# expect: --set:1:16: ladder.spacing.x: no such key 'x': 'ladder.spacing' is a single value
name: set_into_a_value
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
