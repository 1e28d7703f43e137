# yaml-language-server: $schema=../../schemas/sweep.schema.json
# Where does the over-hand behaviour file still learn? Bar spacing against robot mass, with
# the paper's rule and the Broyden learner, tracker noise on (2 mm). 3 x 3 x 2 learners x 2
# repeats = 36 learn runs, each with its own seed.
name: overhand-robustness
description: Over-hand brachiation across bar spacings and robot masses.
scenario: ../overhand.yaml
axes:
  ladder.spacing: [0.36, 0.40, 0.44]              # m: -10 %, default, +10 %
  robot.mass_scale: {start: 0.9, stop: 1.1, num: 3}
  tracker.noise: [0.002]                           # m
learners: [newton, broyden]
seeds: 2
seed: 0
