# expect: 2:8: knots.0: recursive alias
knots: &k [*k]
