# expect: 5:52: indices.th.reference: has no component in the plane yz
name: angle
behaviour: ../../../behaviours/overhand.yaml
indices:
  th: {kind: angle, of: [pelvis, neck], reference: [1, 0, 0], axes: yz, target: 0, tolerance: 0.1}
learning:
  coefficients: [r3, r4]
