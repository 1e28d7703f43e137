# expect: 6:3: ladder.spacing: duplicate key 'spacing' (first at line 4)
name: duplicate
ladder:
  spacing: 0.40
  height: 2.0
  spacing: 0.45
