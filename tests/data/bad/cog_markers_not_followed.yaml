# expect: 8:35: indices.g_cog.of: the tracker estimates 'cog' from the markers hand_r, shoulder_r, shoulder_l, elbow_l, hand_l, pelvis, neck, knee_l, ankle_l: add hand_r, shoulder_r, shoulder_l, elbow_l, neck, knee_l, ankle_l to tracker.markers
name: cog_markers_not_followed
behaviour: ../../../behaviours/overhand.yaml
tracker:
  markers: [hand_l, pelvis]   # too few for the centre-of-gravity model
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
  g_cog: {kind: min_distance, of: cog, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
