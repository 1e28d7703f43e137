# expect: 3:20: robot.free_hand: 'on' is a YAML 1.1 boolean: write true or false, or quote it ("on") if you mean text
name: yaml11
robot: {free_hand: on}
