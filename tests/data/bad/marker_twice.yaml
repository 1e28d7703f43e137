# expect: 8:35: tracker.markers.2: marker 'hand_l' is listed twice
name: marker_twice
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
tracker: {markers: [hand_l, neck, hand_l]}
