# expect: 5:36: indices.d_hand.of: marker 'hand_l' is not followed by the tracker: add it to tracker.markers
name: marker_not_followed
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
tracker: {markers: [neck, pelvis]}
