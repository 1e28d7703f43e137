# expect: @parts/no_release.yaml:5:14: coordinators.locomotion.release: no coordinator says 'release: free hand': a trial needs one (the locomotion that reaches for the target bar)
name: no release
behaviour: parts/no_release.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
