# expect: 3:1: expected a single document in the stream, but found another document
name: one
---
name: two
