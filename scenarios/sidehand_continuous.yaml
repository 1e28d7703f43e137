# yaml-language-server: $schema=../schemas/scenario.schema.json
# Continuous side-hand locomotion (the paper's Figure 21): learn the first side-hand move,
# then `brachi replay RUN_DIR` carries on along a 6-bar ladder.
# Lengths in m, angles in rad, times in s.
name: sidehand_continuous
description: Gorilla Robot II learns the first side-hand move, then moves bar to bar.
behaviour: ../behaviours/sidehand.yaml
seed: 0

robot:
  mass_scale: 1.0           # multiplies every body mass
  free_hand: left

ladder:
  spacing: 0.40             # m between bar axes
  height: 2.0               # m, bar axes above the floor
  count: 6                  # 5 moves for `brachi replay`
  radius: 0.015             # m
  start: 0
  target: 1

tracker:
  rate: 60.0                # Hz
  noise: 0.0                # m, std of marker noise
  filter: 6.0               # Hz, zero-phase low-pass on each marker's track

# p(s) = (d_hand, x_hand, g_cog, theta_body, theta_shld, x_neck). Targets p*: the indices of
# the designed side-hand target motion (see behaviours/sidehand.yaml); tolerances as over-hand's.
indices:
  d_hand:       # minimum distance in the yz plane between the free hand (its grip point) and
    kind: min_distance  # the target bar's axis, up to the grasping moment
    of: hand_l
    to: target_bar
    axes: yz
    target: 0.015
    tolerance: 0.005           # keeps the band inside the jaw's 0.025 m: a catch with margin
  x_hand:       # the free hand's x deviation from the target point at the grasping moment
    kind: deviation     # (side-hand: the hand catches beside the turned body, inward along the bar)
    of: hand_l
    to: target_point
    axes: x
    target: 0.223
    tolerance: 0.03
  g_cog:        # minimum distance between the centre of gravity and the target bar
    kind: min_distance
    of: cog
    to: target_bar
    axes: yz
    target: 0.665
    tolerance: 0.03
  theta_body:   # tilt of the body (pelvis -> neck) from vertical at the grasping moment
    kind: angle
    of: [pelvis, neck]
    reference: [0, 0, 1]
    axes: yz
    target: -0.144
    tolerance: 0.1
  theta_shld:   # rotation of the shoulder line from the bars' direction at the grasping moment
    kind: angle         # (side-hand: the body turned sideways, free shoulder leading)
    of: [shoulder_l, shoulder_r]
    reference: [1, 0, 0]
    axes: xy
    target: -1.088
    tolerance: 0.1
  x_neck:       # deviation of the neck along x from the target point at the grasping moment
    kind: deviation
    of: neck
    to: target_point
    axes: x
    target: 0.349
    tolerance: 0.03

learning:
  learner: newton
  coefficients: [r3, r4, r5, r6, t3, t4]
  alpha: 0.05
  max_steps: 5
  success: catch_and_tolerance  # a held catch with every index within its tolerance

continuous:
  secondary_from: 3.5
  blend: 0.3
  moves: 1                  # learn the first move only; `brachi replay` repeats it
