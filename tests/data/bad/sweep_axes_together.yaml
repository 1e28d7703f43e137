# expect: 7:3: axes.ladder.target: the cell ladder.count=2, ladder.target=2: ladder.target: bar 2 does not exist (count 2)
name: sweep_axes_together
scenario: ../../../scenarios/overhand.yaml
axes:
  # each value is fine alone; count 2 with target 2 is not
  ladder.count: [3, 2]
  ladder.target: [1, 2]
