# expect: 2:12: behaviour: unsupported tag '!include'
behaviour: !include ../../../behaviours/overhand.yaml
