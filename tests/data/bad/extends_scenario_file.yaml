# expect: 2:10: extends: '../../../scenarios/overhand.yaml' is a scenario file (it has 'behaviour:'), not a behaviour file: extends names a behaviour file (the one a scenario's 'behaviour:' names)
extends: ../../../scenarios/overhand.yaml
name: not a tree
