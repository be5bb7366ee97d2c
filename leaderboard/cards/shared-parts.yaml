# Method card of the leaderboard entry shared-parts (leaderboard/SCHEMA.md)
name: shared-parts
method: shared-parts
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: d7864ab9cd5f13eb8bf60e62d3e21c3faf929546
licence: MIT
data:
- proxy-tasks
description: 'No-learning diagnostic: copy each agent body dimension from the expert dimension of the
  same name.'
