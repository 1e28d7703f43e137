# expect: 2:7: name: unsupported tag '!!python/object/apply:os.system'
name: !!python/object/apply:os.system [echo hacked]
