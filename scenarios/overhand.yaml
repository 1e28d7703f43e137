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
# the designed target motion at 0.40 m, level (docs/design.md), and over other gaps and rises
# as `targets:` below says; tolerances: how close counts as achieved.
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

# The targets over the move's geometry. On a gap or rise other than the design's (0.40 m,
# level) the same targets would ask for a motion that belongs to another geometry. At gap g
# and rise h an index's target is its `target` above plus its table's change read at (g, h),
# bilinear between the nodes (held at the edge outside them). Each node's change is that of a
# target motion designed there by tools/design_targets.py: the least change of the learned
# coefficients from the 0.40 m design that catches the bar at d_hand's depth (0.019 m) gently
# (the hand at most 0.3 m/s, the wrist force at most 400 N). The tables are 0 at 0.40 m level,
# where the targets are the design's; d_hand has none: the bar sits at the same depth in the
# jaw on every ladder (docs/design.md, "Targets over the envelope").
targets:
  gaps: [0.30, 0.35, 0.40, 0.45, 0.50]          # m: a row of each table per gap
  rises: [-0.08, -0.04, 0.00, 0.04, 0.08]   # m: a value in each row per rise
  change:                 # p* - target (m or rad, as the index)
    x_hand:
      - [-0.1192, -0.0889, -0.0481, -0.0278, -0.0203]   # gap 0.30
      - [-0.0771, -0.0555, -0.0081, -0.0075, -0.0053]   # gap 0.35
      - [-0.0084, -0.0031,  0.0000,  0.0184,  0.0337]   # gap 0.40
      - [ 0.0473,  0.0490,  0.0585,  0.0661,  0.0749]   # gap 0.45
      - [ 0.0809,  0.0874,  0.0925,  0.0993,  0.1113]   # gap 0.50
    g_cog:
      - [-0.0038, -0.0029,  0.0151,  0.0008,  0.0138]   # gap 0.30
      - [ 0.0027,  0.0183,  0.0071,  0.0142,  0.0284]   # gap 0.35
      - [-0.0579, -0.0223,  0.0000,  0.0185,  0.0242]   # gap 0.40
      - [-0.0457, -0.0261, -0.0149,  0.0009, -0.0035]   # gap 0.45
      - [-0.0482, -0.0337, -0.0282, -0.0229, -0.0247]   # gap 0.50
    theta_body:
      - [-0.2832, -0.1751, -0.1871,  0.0215,  0.0586]   # gap 0.30
      - [-0.2836, -0.2675, -0.1216, -0.0023,  0.0135]   # gap 0.35
      - [ 0.1731, -0.0224,  0.0000,  0.0076,  0.0192]   # gap 0.40
      - [ 0.1329, -0.0176,  0.0762,  0.0706,  0.1474]   # gap 0.45
      - [ 0.1144,  0.0564,  0.1437,  0.2166,  0.3035]   # gap 0.50
    theta_shld:
      - [ 0.1307,  0.0944,  0.0822,  0.1162,  0.1687]   # gap 0.30
      - [ 0.0456,  0.0598,  0.0156,  0.0601,  0.1131]   # gap 0.35
      - [-0.0388, -0.0407,  0.0000,  0.0160,  0.0660]   # gap 0.40
      - [-0.0903, -0.0833, -0.0728, -0.0277,  0.0262]   # gap 0.45
      - [-0.0835, -0.0789, -0.0661, -0.0415,  0.0067]   # gap 0.50
    x_neck:
      - [ 0.0011, -0.0127, -0.0125, -0.0222, -0.0241]   # gap 0.30
      - [-0.0063, -0.0111, -0.0167, -0.0197, -0.0178]   # gap 0.35
      - [ 0.0177,  0.0151,  0.0000, -0.0078, -0.0044]   # gap 0.40
      - [ 0.0241,  0.0277,  0.0191,  0.0130,  0.0171]   # gap 0.45
      - [ 0.0349,  0.0350,  0.0302,  0.0271,  0.0303]   # gap 0.50

learning:
  learner: damped               # Levenberg-Marquardt on an affine fit of every trial
  # the paper's six locomotion coefficients but the swing's energy, the leg swing's
  # amplitude r1, in place of t4 (the second body rotation's timing, which the learning left
  # at 0.99): a 0.50 m gap with a rise needs a bigger swing, a 0.30 m drop a smaller one
  coefficients: [r1, r3, r4, r5, r6, t3]
  alpha: 0.05                   # the paper's probe offset
  alphas: {jacobian: 0.15}      # the learner that keeps its first W probes it above the noise
  max_steps: 5
  success: catch_and_tolerance  # a held catch with every index within its tolerance
