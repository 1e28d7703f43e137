# yaml-language-server: $schema=../../schemas/sweep.schema.json
# Does the over-hand behaviour file still learn when the task changes? Issue 13's robustness
# set and the grid around it: bar spacing -15 %, -8 %, 0, +8 %, +15 % against robot mass
# x0.9, x1, x1.1, tracker noise off and 2 mm, the paper's rule and the learner that keeps
# its W (docs/learners.md), 3 seeds: 5 x 3 x 2 x 2 x 3 = 180 learn runs, each with its own
# seed, each within the trials of the paper's 5 steps (25).
name: overhand-robustness
description: Over-hand brachiation across bar spacings, robot masses and tracker noise.
scenario: ../overhand.yaml
axes:
  ladder.spacing: [0.34, 0.368, 0.40, 0.432, 0.46]   # m: -15 %, -8 %, default, +8 %, +15 %
  robot.mass_scale: {start: 0.9, stop: 1.1, num: 3}
  tracker.noise: [0.0, 0.002]                          # m
learners: [newton, jacobian]
seeds: 3
seed: 0
