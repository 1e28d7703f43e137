# yaml-language-server: $schema=../schemas/scenario.schema.json
# Over-hand brachiation: learn the locomotion coordinator's six coefficients (the paper's
# experiment). Lengths in m, angles in rad, times in s.
name: overhand
description: Gorilla Robot II learns to swing from bar 0 to bar 1 over-hand.
behaviour: ../behaviours/overhand.yaml
seed: 0

robot:
  mass_scale: 1.0           # multiplies every body mass
  free_hand: left

ladder:
  spacing: 0.40             # m between bar axes
  height: 2.0               # m, bar axes above the floor
  count: 3
  radius: 0.015             # m
  start: 0
  target: 1

tracker:
  rate: 60.0                # Hz
  noise: 0.0                # m, std of marker noise
  filter: 6.0               # Hz, zero-phase low-pass on each marker's track

# p(s) = (d_hand, x_hand, g_cog, theta_body, theta_shld, x_neck). Targets p*: the indices of
# the designed target motion (docs/design.md); tolerances: how close counts as achieved.
indices:
  d_hand:       # minimum distance in the yz plane between the free hand (its grip point) and
    kind: min_distance  # the target bar's axis, up to the grasping moment: at a catch, how far
    of: hand_l          # from the jaw's centre the bar stopped (the jaw's radius is 0.025 m)
    to: target_bar
    axes: yz
    target: 0.019
    tolerance: 0.005           # keeps the band inside the jaw's 0.025 m: a catch with margin
  x_hand:       # the free hand's x deviation from the target point at the grasping moment
    kind: deviation
    of: hand_l
    to: target_point
    axes: x
    target: 0.147
    tolerance: 0.03
  g_cog:        # minimum distance between the centre of gravity and the target bar
    kind: min_distance
    of: cog
    to: target_bar
    axes: yz
    target: 0.648
    tolerance: 0.03
  theta_body:   # tilt of the body (ankles -> neck) from vertical at the grasping moment
    kind: angle
    of: [ankle_l, neck]
    reference: [0, 0, 1]
    axes: yz
    target: 0.541
    tolerance: 0.1
  theta_shld:   # rotation of the shoulder line from the bars' direction at the grasping moment
    kind: angle
    of: [shoulder_l, shoulder_r]
    reference: [1, 0, 0]
    axes: xy
    target: -0.311
    tolerance: 0.1
  x_neck:       # deviation of the neck along x from the target point at the grasping moment
    kind: deviation
    of: neck
    to: target_point
    axes: x
    target: 0.221
    tolerance: 0.03

learning:
  learner: newton
  coefficients: [r3, r4, r5, r6, t3, t4]
  alpha: 0.05                   # the paper's probe offset
  alphas: {jacobian: 0.15}      # the learner that keeps its first W probes it above the noise
  max_steps: 5
  success: catch_and_tolerance  # a held catch with every index within its tolerance
