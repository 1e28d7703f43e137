# expect: 2:10: file is not UTF-8 text
name: café
