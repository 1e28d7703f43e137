# expect: 5:14: mapping values are not allowed here
name: indent
robot:
  free_hand: left
   mass_scale: 1.0
