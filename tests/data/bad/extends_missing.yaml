# expect: 2:10: extends: no such file '{here}/overhand.yaml'
extends: overhand.yaml
