# expect: 6:3: axes.learning.learner: each cell's learner is one of the sweep's `learners:`: an axis on the learner would be overridden; list them there
name: learner axis
scenario: ../../../scenarios/overhand.yaml
axes:
  ladder.spacing: [0.40, 0.42]
  learning.learner: [newton, cma]
