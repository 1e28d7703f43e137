# set: tracker.markers.0=neck
# expect: --set:1:17: tracker.markers.0: no item 0 in 'tracker.markers': the file does not give 'tracker.markers' (its default is used); give the whole list in the file
name: set_default_list_item
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
