# expect: 1:1: the file must be a mapping of keys such as 'name: ...', it is empty
