# expect: 2:1: the file must be a mapping of keys such as 'name: ...', got a list
- name: list
