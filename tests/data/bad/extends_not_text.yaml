# expect: 2:10: extends: must be the path of a behaviour file, relative to this file, got ['a.yaml', 'b.yaml']
extends: [a.yaml, b.yaml]
