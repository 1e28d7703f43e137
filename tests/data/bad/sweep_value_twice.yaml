# expect: 5:20: learners.1: learner 'newton' is listed twice: its cells would be the same cells
# expect: 7:32: axes.ladder.spacing.2: value 0.4 is listed twice: its cells would be the same cells (`seeds:` repeats every cell)
name: value twice
scenario: ../../../scenarios/overhand.yaml
learners: [newton, newton]
axes:
  ladder.spacing: [0.40, 0.42, 0.40]
