# expect: @bool_as_number.yaml:8:21: robot.mass_scale: must be a number, got true
name: sweep_base_broken
scenario: bool_as_number.yaml
axes:
  ladder.spacing: [0.4]
