# expect: 5:3: axes.seed: each cell's seed is drawn from the sweep's `seed:` (`seeds:` repeats every cell): an axis on the seed would be overridden
name: sweep_seed_axis
scenario: ../../../scenarios/overhand.yaml
axes:
  seed: [1, 2]
