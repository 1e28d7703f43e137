# expect: 3:18: ladder.height: non-finite number '.inf' is not allowed
name: inf
ladder: {height: .inf}
