# expect: 8:29: tracker.markers.1: unknown marker 'nek' (did you mean 'neck'?)
name: unknown_marker
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
tracker: {markers: [hand_l, nek]}
