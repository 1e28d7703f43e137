# yaml-language-server: $schema=../schemas/scenario.schema.json
# Continuous side-hand locomotion (the paper's Figure 21) along a 6-bar ladder: learn the first
# side-hand move as scenarios/sidehand.yaml does, then the later moves one after another, each
# from where the one before left the robot; `brachi replay RUN_DIR` crosses the ladder.
# Lengths in m, angles in rad, times in s.
name: sidehand_continuous
description: Gorilla Robot II learns to move side-hand bar to bar, move by move.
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

# Continuous locomotion, with over-hand's settings (scenarios/continuous.yaml) and one more
# later-move index, the hand's turn from the bar (hand_turn below): after each
# sensed catch the robot hangs from both bars for release_delay, the rear hand lets go, and the
# tree from secondary_from (s) on is the secondary swing, then locomotion with the arms' roles
# swapped. A later side-hand move starts with its body turned the other way: the catch before
# left the new free shoulder about 1.0 rad behind (0.5 rad when locomotion starts), so it must
# turn about 1.5 rad to reach its bar with that shoulder leading, where the first move turns
# 1.1 rad from square. The first move's coefficients turn it 1.0 rad and the hand misses by
# 0.15 m: each later move is learned in place (docs/design.md, "Continuous locomotion").
continuous:
  secondary_from: 3.7
  blend: 0.3
  release_delay: 1.0
  moves: 5                  # bar 0 -> 1 as scenarios/sidehand.yaml, then 1 -> 2, ..., 4 -> 5
  # a later move starts swinging: the leg swing's amplitude r1 (its energy) is learned in
  # place of the second body rotation's timing t4
  coefficients: [r1, r3, r4, r5, r6, t3]
  # ... and reaches the bar in its own posture: it is learned to where the hand and the
  # centre of gravity arrive, to the hand arriving slowly (a jaw closes below
  # grip.max_speed, 0.5 m/s) and, side-hand, square enough to the bar (a jaw closes within
  # grip.max_misalignment, 0.6 rad), not to the first move's posture at the catch
  indices:
    d_hand: same
    x_hand: same
    g_cog: same
    hand_turn:  # the free hand's grip axis from the bars' at the grasping moment: the elbow's
      kind: normal_angle  # hinge, the normal of the free arm's plane (move 0 catches at
      of: [shoulder_l, elbow_l, hand_l]  # 0.48). Without it, a move whose secondary swing
      reference: [1, 0, 0]  # starts at 3.5 s reaches the bar at 15 mm and 0.17 m/s, every
      target: 0.45          # index in tolerance, but turned 0.77 rad: never caught
      tolerance: 0.1        # keeps the band inside the jaw's 0.6 rad
    v_hand:     # the free hand's speed at the grasping moment (tracker, central difference)
      kind: speed
      of: hand_l
      axes: xyz
      target: 0.1
      tolerance: 0.15
  learner: damped           # Levenberg-Marquardt on an affine fit of all its trials
  max_steps: 12             # a later move's budget: 67 trials (then up to 2 more attempts)
