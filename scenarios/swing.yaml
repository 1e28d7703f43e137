# yaml-language-server: $schema=../schemas/scenario.schema.json
# Over-hand brachiation along scenarios/long.yaml's ladder (31 bars 0.40 m apart) in the swing
# gait: no hanging from both bars, no secondary swing. Each later move starts at the catch
# before, lets go with the rear hand soon after it (a learned release) and runs locomotion at
# once on the swing the catch left: catch to catch about 1.1 s, where long.yaml's hang-and-pump
# gait (the paper's Figure 21) takes 3.6 s. Move 0 is scenarios/overhand.yaml's. Lengths in m,
# angles in rad, times in s.
name: swing
description: Gorilla Robot II swings bar to bar along a 31-bar ladder, catch to catch.
behaviour: ../behaviours/overhand.yaml
seed: 0

robot:
  mass_scale: 1.0           # multiplies every body mass
  free_hand: left

ladder:
  spacing: 0.40             # m between bar axes
  height: 2.0               # m, bar axes above the floor
  count: 31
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
  moves: 30                 # bar 0 -> 1 as scenarios/overhand.yaml, then 1 -> 2, ..., 29 -> 30
  # a later move learns locomotion's amplitudes and timings (the paper's six, r1's secondary
  # swing being gone) and its release
  coefficients: [r3, r4, r5, r6, t3, t2]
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
      kind: normal_angle  # hinge, the normal of the free arm's plane. Without it 2 of 6
      of: [shoulder_l, elbow_l, hand_l]  # settings stalled with the hand at the bar, slow, its
      reference: [1, 0, 0]  # grip turned 37-39 degrees: past the jaw's 34.4
      target: 0.25
      tolerance: 0.25       # the band 0-0.5 rad: 0.1 rad inside the jaw's 0.6
  learner: damped           # Levenberg-Marquardt on an affine fit of all its trials
  max_steps: 12             # a later move's budget: 73 trials (then up to 3 more attempts)
  attempts: 4
  success: catch_and_tolerance  # a later move is learned at a held catch with every index
                                # within its tolerance, not at its first held catch
