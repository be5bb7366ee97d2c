# Method card of the leaderboard entry shared-parts (leaderboard/SCHEMA.md)
name: shared-parts
method: shared-parts
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: b0229bf454b7b3ffce2bb59d8435ade41842c281
licence: MIT
data:
- proxy-tasks
description: 'No-learning diagnostic: copy each agent body dimension from the expert dimension of the
  same name.'
