# yaml-language-server: $schema=../schemas/scenario.schema.json
# Over-hand brachiation on any ladder in the envelope (gaps 0.30-0.50 m, rises up to 0.08 m):
# scenarios/irregular.yaml with targets that follow each move's gap and rise (`targets:` for
# the first move, `continuous.targets:` for the later ones) and a first move that learns the
# swing's energy r1, as scenarios/overhand.yaml; its later moves also learn each arm's
# shoulder roll apart from its reach and lift (r7, r8 of behaviours/overhand_roll.yaml).
# Its own ladder is irregular.yaml's; give it another with `brachi learn random_ladders
# --ladder FILE` (a file of `brachi ladder random`), or learn many with `brachi envelope
# random_ladders --no-grid --ladders 20` (docs/design.md, "Targets over the envelope").
# Lengths in m, angles in rad, times in s.
name: random_ladders
description: Gorilla Robot II learns to cross a ladder of any gaps and rises in the envelope.
behaviour: ../behaviours/overhand_roll.yaml   # overhand.yaml, the arms' rolls apart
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

# The first move's targets over its gap and rise: the same tables as scenarios/overhand.yaml
# (tools/design_targets.py; docs/design.md, "Targets over the envelope"), 0 at 0.40 m level.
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

learning:                   # the first move's, as scenarios/overhand.yaml's
  learner: damped
  coefficients: [r1, r3, r4, r5, r6, t3]
  alpha: 0.05
  alphas: {jacobian: 0.15}
  max_steps: 5
  success: catch_and_tolerance  # a held catch with every index within its tolerance
  bounds: [0.1, 3.0]        # every learned coefficient (the later moves' too) within these:
                            # wider than the default [0.25, 2.5], where later moves pressed
                            # on r4 and r5; 42 of 60 random ladders learned, 27 in the
                            # default box (with six later-move coefficients; docs/design.md,
                            # "Targets over the envelope")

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
  # place of the second body rotation's timing t4; and r7 and r8, how far the free and the
  # supporting arm roll (the hand's and the body's place along the bars) apart from how far
  # they reach and lift (docs/design.md, "Targets over the envelope")
  coefficients: [r1, r3, r4, r5, r6, t3, r7, r8]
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
  max_steps: 12             # a later move's budget: 89 trials (then up to 3 more attempts)
  success: catch_and_tolerance  # every move learned into tolerance, not only held
  attempts: 4               # starts a move may take (each retry a safety rail)
  backtrack: 3              # a move not learned from where the catch before left the robot
                            # is tried again from up to 3 other held catches of the move
                            # before, learned again (a safety rail): every move learned on
                            # 19 of 20 random ladders (seeds 0-19), 65 of 80 over seeds 0-79
                            # (docs/design.md, "Targets over the envelope")

  # the later moves' targets over each move's gap and rise, as the first move's: target
  # motions of a later move (after a 0.40 m level first move) designed at each node by
  # tools/design_targets.py design --later (docs/targets/irregular-later.json; 24 of 25 nodes
  # catch gently, 0.50 m +0.08 m holds its best try); d_hand and v_hand keep theirs
  targets:
    gaps: [0.30, 0.35, 0.40, 0.45, 0.50]          # m: a row of each table per gap
    rises: [-0.08, -0.04, 0.00, 0.04, 0.08]   # m: a value in each row per rise
    change:                 # p* - target (m or rad, as the index)
      x_hand:
        - [-0.0820, -0.0546, -0.0545, -0.0368, -0.0299]   # gap 0.30
        - [-0.0084, -0.0035, -0.0263, -0.0172, -0.0042]   # gap 0.35
        - [-0.0026, -0.0017,  0.0000,  0.0175,  0.0300]   # gap 0.40
        - [ 0.0577,  0.0476,  0.0501,  0.0626,  0.0929]   # gap 0.45
        - [ 0.1454,  0.1123,  0.1096,  0.1353,  0.1915]   # gap 0.50
      g_cog:
        - [-0.0119, -0.0145, -0.0123,  0.0224,  0.0293]   # gap 0.30
        - [-0.0237, -0.0296, -0.0050,  0.0154,  0.0343]   # gap 0.35
        - [ 0.0204, -0.0049,  0.0000,  0.0225,  0.0410]   # gap 0.40
        - [ 0.0165, -0.0020,  0.0027,  0.0240,  0.0572]   # gap 0.45
        - [ 0.0043, -0.0136, -0.0050,  0.0298,  0.0580]   # gap 0.50
