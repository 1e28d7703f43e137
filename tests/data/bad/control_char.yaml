# expect: 2:9: character #x07 is not allowed in YAML
name: bell
