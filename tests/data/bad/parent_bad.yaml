# expect: 4:14: description: must be text, got 5
extends: ../../../behaviours/overhand.yaml
name: bad parent
description: 5
