# expect: 5:19: axes.ladder.spacing: an axis needs at least one value
name: sweep_empty_axis
scenario: ../../../scenarios/overhand.yaml
axes:
  ladder.spacing: []
seeds: 2
