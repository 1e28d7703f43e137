# set: ladder.spacing
# expect: --set:1:1: expected KEY=VALUE, got 'ladder.spacing'
name: set_no_equals
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
