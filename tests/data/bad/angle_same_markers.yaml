# expect: 5:25: indices.th.of: an angle needs two different markers
name: angle
behaviour: ../../../behaviours/overhand.yaml
indices:
  th: {kind: angle, of: [neck, neck], reference: [0, 0, 1], axes: yz, target: 0, tolerance: 0.1}
learning:
  coefficients: [r3, r4]
