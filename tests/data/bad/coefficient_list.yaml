# expect: 8:22: learning.coefficients.1: no behaviour names coefficient 'r7'
# expect: 8:26: learning.coefficients.2: coefficient 'r3' is listed twice
name: coefficients
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r7, r3]
