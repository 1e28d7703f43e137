# expect: 12:20: ladder.bars.2.z: must be greater than 1.2, got -0.5
name: ladder_bar_below_floor
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
ladder:
  bars:
    - {y: 0.00, z: 2.0}
    - {y: 0.40, z: 2.0}
    - {y: 0.80, z: -0.5}
