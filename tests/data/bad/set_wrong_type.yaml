# set: ladder.spacing=wide
# expect: --set:1:16: ladder.spacing: must be a number, got 'wide'
name: set_wrong_type
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
