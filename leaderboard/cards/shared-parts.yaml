# Method card of the leaderboard entry shared-parts (leaderboard/SCHEMA.md)
name: shared-parts
method: shared-parts
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 965b71dd3d3cade93523e8c5435486b8bfc22ea6
licence: MIT
data:
- proxy-tasks
description: 'No-learning diagnostic: copy each agent body dimension from the expert dimension of the
  same name.'
