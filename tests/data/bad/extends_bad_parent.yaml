# expect: @parent_bad.yaml:4:14: description: must be text, got 5
extends: parent_bad.yaml
name: child of a bad parent
