# set: ladder.spacing=[0.4]
# expect: --set:1:16: ladder.spacing: VALUE must be a single value (a number, text, true/false or null)
name: set_list_value
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
