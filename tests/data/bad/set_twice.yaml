# set: ladder.spacing=0.42
# set: robot.mass_scale=1.1
# set: ladder.spacing=0.45
# expect: --set:3:1: ladder.spacing: also given as --set 'ladder.spacing=0.42': one of the two would be ignored; give it once
name: set_twice
behaviour: ../../../behaviours/overhand.yaml
indices:
  d_hand: {kind: min_distance, of: hand_l, to: target_bar, axes: yz, target: 0.0, tolerance: 0.05}
learning:
  coefficients: [r3, r4]
