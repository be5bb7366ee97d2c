# Method card of the leaderboard entry shared-parts (leaderboard/SCHEMA.md)
name: shared-parts
method: shared-parts
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 614f22676d6d1b6d5717658d4e66ae5ed2cef957-dirty
licence: MIT
data:
- proxy-tasks
description: 'No-learning diagnostic: copy each agent body dimension from the expert dimension of the
  same name.'
