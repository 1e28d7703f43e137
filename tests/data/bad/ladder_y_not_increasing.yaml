# expect: 12:11: ladder.bars.2.y: y must increase along the ladder (travel order), got 0.3 after 0.4
name: ladder_y_not_increasing
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
ladder:
  bars:
    - {y: 0.00, z: 2.0}
    - {y: 0.40, z: 2.0}
    - {y: 0.30, z: 2.0}
