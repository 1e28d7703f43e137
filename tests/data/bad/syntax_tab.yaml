# expect: 3:1: found character '\t' that cannot start any token
robot:
	mass_scale: 1.0
