# yaml-language-server: $schema=../schemas/scenario.schema.json
# Side-hand brachiation: the same learning on the redesigned behaviour file (the paper's
# second experiment). Lengths in m, angles in rad, times in s.
name: sidehand
description: Gorilla Robot II learns to swing from bar 0 to bar 1 side-hand.
behaviour: ../behaviours/sidehand.yaml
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

  v_hand:       # the free hand's speed at the grasping moment (tracker, central difference):
    kind: speed # the side-hand hand comes in fast (0.4 m/s at the design geometry, the jaw
    of: hand_l  # closes below 0.5 m/s), and off it the six indices above can all be met by a
    axes: xyz   # motion whose hand passes the bar too fast to be caught
    target: 0.2
    tolerance: 0.15

# The targets over the move's geometry, as scenarios/overhand.yaml's: the change of each index
# of a side-hand target motion designed at each node by tools/design_targets.py
# (docs/targets/sidehand.json: the hand at most 0.4 m/s, the wrist force at most 520 N), 0 at
# 0.40 m level; d_hand and v_hand keep theirs (docs/design.md, "Targets over the envelope").
targets:
  gaps: [0.30, 0.35, 0.40, 0.45, 0.50]          # m: a row of each table per gap
  rises: [-0.08, -0.04, 0.00, 0.04, 0.08]   # m: a value in each row per rise
  change:                 # p* - target (m or rad, as the index)
    x_hand:
      - [-0.2051, -0.1839, -0.1348, -0.0962, -0.0961]   # gap 0.30
      - [-0.1545, -0.1536, -0.0427, -0.0087, -0.0109]   # gap 0.35
      - [-0.0950, -0.0539,  0.0000,  0.0154,  0.0636]   # gap 0.40
      - [-0.0565,  0.0001,  0.0516,  0.1058,  0.1326]   # gap 0.45
      - [ 0.0142,  0.0326,  0.1101,  0.1980,  0.0673]   # gap 0.50
    g_cog:
      - [-0.0076,  0.0019,  0.0156,  0.0310,  0.0355]   # gap 0.30
      - [-0.0471, -0.0461,  0.0180,  0.0277,  0.0419]   # gap 0.35
      - [-0.0536, -0.0526,  0.0000,  0.0345,  0.0451]   # gap 0.40
      - [-0.0272, -0.0090,  0.0205,  0.0272,  0.0000]   # gap 0.45
      - [-0.0076, -0.0076,  0.0100,  0.0075, -0.0265]   # gap 0.50
    theta_body:
      - [-0.1531, -0.1496, -0.1282, -0.0952, -0.0449]   # gap 0.30
      - [-0.1258, -0.0323, -0.1133, -0.0598,  0.0015]   # gap 0.35
      - [-0.0428, -0.0060,  0.0000,  0.0192,  0.0651]   # gap 0.40
      - [-0.0424,  0.0024,  0.0163,  0.1047,  0.1367]   # gap 0.45
      - [-0.0321,  0.0830,  0.1319,  0.3544,  0.0138]   # gap 0.50
    theta_shld:
      - [ 0.6982,  0.6223,  0.4876,  0.4014,  0.2995]   # gap 0.30
      - [ 0.1636,  0.1782,  0.4329,  0.2205,  0.1388]   # gap 0.35
      - [-0.0015, -0.0076,  0.0000,  0.0044, -0.0142]   # gap 0.40
      - [-0.0877, -0.1285, -0.1051, -0.2008, -0.1118]   # gap 0.45
      - [-0.1985, -0.3031, -0.3207, -0.6096,  0.4411]   # gap 0.50
    x_neck:
      - [-0.1336, -0.1396, -0.1370, -0.1282, -0.1110]   # gap 0.30
      - [-0.0256, -0.0277, -0.1314, -0.1081, -0.0780]   # gap 0.35
      - [ 0.0087,  0.0184,  0.0000, -0.0358, -0.0368]   # gap 0.40
      - [ 0.0056,  0.0207, -0.0081,  0.0165,  0.0085]   # gap 0.45
      - [-0.0048,  0.0480,  0.0263,  0.1062, -0.0647]   # gap 0.50

learning:
  learner: damped               # Levenberg-Marquardt on an affine fit of every trial
  # as over-hand: the swing's energy r1 in place of a timing; for side-hand t6, arm
  # reaching's timing, in place of t3 and t4
  coefficients: [r1, r3, r4, r5, r6, t6]
  alpha: 0.05
  alphas: {jacobian: 0.15}
  max_steps: 5
  success: catch_and_tolerance  # a held catch with every index within its tolerance
