# yaml-language-server: $schema=../schemas/scenario.schema.json
# Side-hand brachiation along an 11-bar uniform ladder in the swing gait of scenarios/swing.yaml
# (each later move from the catch before to its own, its release learned with the rest): the
# first move as scenarios/sidehand.yaml learns it, then every later move into tolerance. A
# later side-hand move turns the body from one side to the other about the arm that just
# caught, more than the first move's turn from square: it starts from the periodic move's
# designed coefficients (continuous.initial below). Lengths in m, angles in rad, times in s.
name: swing_sidehand
description: Gorilla Robot II swings side-hand bar to bar along an 11-bar ladder.
behaviour: ../behaviours/sidehand.yaml
seed: 0

robot:
  mass_scale: 1.0           # multiplies every body mass
  free_hand: left

ladder:
  spacing: 0.40             # m between bar axes
  height: 2.0               # m, bar axes above the floor
  count: 11                 # 10 moves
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
  bounds: [0.25, 3.5]       # room above the later moves' designed r4, 2.12 (move 0: 1.41)

# Continuous locomotion in the swing gait (docs/design.md, "The swing gait"): a later move
# starts at the sensed catch before it (the catching arm's wrist sensor reads the body's load)
# with every set-point frozen there; release_delay x t2 later its free hand, the rear one, lets
# go and the tree plays from secondary_from (4.88: the locomotion coordinator, so no secondary
# swing), blended from the frozen set-points over `blend`. So a later move runs catch to catch
# and is learned from a start taken at the catch before it: its release timing with the rest.
continuous:
  gait: swing
  release_delay: 0.1        # s from the sensed catch to the rear hand letting go, at t2 = 1
  release_timing: t2        # the coefficient that times it: body rotation 1's timing, whose
                            # primitive is flat (t2 moves nothing the tree plays)
  secondary_from: 4.88      # the tree from locomotion's start: no secondary swing
  blend: 0.5                # s; 0.3 drops the legs from the catch's kick faster than a hip
                            # servo's no-load speed (7.0-7.5 rad/s measured)
  moves: 10                 # bar 0 -> 1 as scenarios/sidehand.yaml, then 1 -> 2, ..., 9 -> 10
  # a later move learns locomotion's amplitudes and timings (the paper's six, r1's secondary
  # swing being gone) and its release
  coefficients: [r3, r4, r5, r6, t3, t2]
  # the periodic move's designed start: a later side-hand move turns the body about 2.1 rad
  # about the arm that just caught (from one side to the other), where move 0 turns 1.1 rad
  # from square and its coefficients (r4 1.41, t4 1.03) pass the bar 0.105 m off at 0.85 m/s.
  # Found offline: 400 random trials of move 1 from move 0's learned catch (uniform in r3
  # 0.5-1.5, r4 1.8-2.5, t4 0.6-1.0, r5 0.5-2.0, r6 1.2-2.5, t3 0.7-1.3, the release 0.25-2,
  # seed 0), 33 held; these are the held ones' medians. t4, which no move learns (a 0.05 step
  # of it moves the hand 0.12 m), stays there in every later move (docs/design.md)
  initial: {r3: 1.0, r4: 2.12, t4: 0.70, r5: 0.85, r6: 1.57, t3: 0.99}
  # ... to where the hand and the centre of gravity arrive, to the hand arriving slowly (a jaw
  # closes below grip.max_speed, 0.5 m/s) and square enough to the bar (within
  # grip.max_misalignment, 0.6 rad)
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
    hand_turn:  # the free hand's grip axis from the bars' at the grasping moment: the elbow's
      kind: normal_angle  # hinge, the normal of the free arm's plane (move 0 catches at 0.48;
      of: [shoulder_l, elbow_l, hand_l]  # a later swing move comes in squarer, 0.1-0.4)
      reference: [1, 0, 0]
      target: 0.25
      tolerance: 0.25       # the band 0-0.5 rad: 0.1 rad inside the jaw's 0.6
  learner: damped           # Levenberg-Marquardt on an affine fit of all its trials
  max_steps: 12             # a later move's budget: 73 trials (then up to 3 more attempts)
  attempts: 4
  success: catch_and_tolerance  # a later move is learned at a held catch with every index
                                # within its tolerance, not at its first held catch
