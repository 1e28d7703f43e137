# expect: 2:10: extends: cycle: extends_self.yaml extends extends_self.yaml
extends: ./extends_self.yaml
