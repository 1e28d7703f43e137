# set: ladders.spacing=0.45
# expect: --set:1:1: ladders.spacing: no such key 'ladders' in the file (did you mean 'ladder'?)
name: set_no_such_section
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
