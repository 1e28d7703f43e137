# expect: @extends_cycle_a.yaml:2:10: extends: cycle: extends_cycle_b.yaml extends extends_cycle_a.yaml extends extends_cycle_b.yaml
extends: extends_cycle_a.yaml
name: b
