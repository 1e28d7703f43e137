# yaml-language-server: $schema=../schemas/scenario.schema.json
# Over-hand brachiation along an irregular ladder: ten bars at unequal gaps (0.34-0.46 m) and
# heights (rises and drops up to 0.08 m between neighbours). `brachi learn` learns the moves
# one after another, each from where the one before left the robot; `brachi replay RUN_DIR`
# crosses the whole ladder in one simulation. Lengths in m, angles in rad, times in s.
name: irregular
description: Gorilla Robot II learns to cross an irregular ladder over-hand, move by move.
behaviour: ../behaviours/overhand.yaml
seed: 0

robot:
  mass_scale: 1.0           # multiplies every body mass
  free_hand: left

ladder:
  bars:                     # bar axes (m) in travel order; the first move is overhand.yaml's
    - {y: 0.00, z: 2.00}
    - {y: 0.40, z: 2.00}
    - {y: 0.78, z: 2.04}    # gap 0.38, rise +0.04
    - {y: 1.22, z: 2.00}    # gap 0.44, drop 0.04
    - {y: 1.58, z: 2.06}    # gap 0.36, rise +0.06
    - {y: 2.00, z: 2.02}    # gap 0.42, drop 0.04
    - {y: 2.34, z: 1.96}    # gap 0.34, drop 0.06
    - {y: 2.80, z: 2.00}    # gap 0.46, rise +0.04
    - {y: 3.18, z: 2.08}    # gap 0.38, rise +0.08
    - {y: 3.56, z: 2.02}    # gap 0.38, drop 0.06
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
  alpha: 0.05
  max_steps: 5
  success: catch_and_tolerance  # a held catch with every index within its tolerance

# Continuous locomotion: after each sensed catch the robot hangs from both bars for
# release_delay (its swing settles), the rear hand lets go, and the tree from secondary_from
# (s) on is the secondary swing (the latter part of the preliminary swing: its last 1.18 s,
# about three quarters of a swing period); then locomotion again with the arms' roles
# swapped. `brachi learn` learns the moves one after another, each from the state the move
# before it left (docs/design.md, "Continuous locomotion").
continuous:
  secondary_from: 3.7
  blend: 0.3
  release_delay: 1.0
  moves: 9                  # bar 0 -> 1 as scenarios/overhand.yaml, then 1 -> 2, ..., 8 -> 9
  # a later move starts swinging: the leg swing's amplitude r1 (its energy) is learned in
  # place of the second body rotation's timing t4
  coefficients: [r1, r3, r4, r5, r6, t3]
  # ... and reaches the bar in its own posture: it is learned to where the hand and the
  # centre of gravity arrive, and to the hand arriving slowly (a jaw closes below
  # grip.max_speed, 0.5 m/s), not to the first move's posture at the catch
  indices:
    d_hand: same
    x_hand: same
    g_cog: same
    v_hand:     # the free hand's speed at the grasping moment (tracker, central difference)
      kind: speed
      of: hand_l
      axes: xyz
      target: 0.1
      tolerance: 0.15
  learner: damped           # Levenberg-Marquardt on an affine fit of all its trials
  max_steps: 12             # a later move's budget: 67 trials (then up to 2 more attempts)
  # success: catch (the default): a move ends at its first held catch, which the output calls
  # learned only with every index within its tolerance; --set continuous.success=
  # catch_and_tolerance learns every move into tolerance, in more trials (docs/commands.md)
