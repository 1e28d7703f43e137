# expect: 4:1: expected ',' or '}', but got '<stream end>' (while parsing a flow mapping at line 3)
name: syntax
ladder: {spacing: 0.4, height: 2.0
