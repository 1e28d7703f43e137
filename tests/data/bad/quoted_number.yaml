# expect: 8:19: ladder.spacing: must be a number, got '0.4'
name: quoted_number
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
ladder: {spacing: "0.4"}
