# expect: 12:11: ladder.bars.2.y: the gap from bar 1 is 1.2 m, outside 0.2-1 m
name: ladder_gap_too_wide
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
ladder:
  bars:
    - {y: 0.00, z: 2.0}
    - {y: 0.40, z: 2.0}
    - {y: 1.60, z: 2.0}
