# expect: 6:21: axes.robot.mass_scale: must be a list
# expect: 6:50: axes.robot.mass_scale.num: 1 value is start (0.9) alone: stop (1.1) would be ignored; give num >= 2, or a list
name: range of one
scenario: ../../../scenarios/overhand.yaml
axes:
  robot.mass_scale: {start: 0.9, stop: 1.1, num: 1}
