# expect: 8:15: trial.hold: must be a number, got 'long'
name: text_for_number
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
trial: {hold: long}
