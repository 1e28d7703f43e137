# expect: 4:1: axes: 100,000,000,000 cells (100 x 100 x 100 x 100 x 100 axis values x 1 learners x 10 seeds) is more than 10,000: a sweep is one learn run a cell
name: sweep_too_many_cells
scenario: ../../../scenarios/overhand.yaml
axes:
  ladder.spacing: {start: 0.3, stop: 0.5, num: 100}
  robot.mass_scale: {start: 0.9, stop: 1.1, num: 100}
  tracker.noise: {start: 0, stop: 0.002, num: 100}
  ladder.radius: {start: 0.01, stop: 0.02, num: 100}
  ladder.height: {start: 1.9, stop: 2.1, num: 100}
seeds: 10
