# expect: 2:11: learning: 'yes' is a YAML 1.1 boolean: write true or false, or quote it ("yes") if you mean text
learning: yes
