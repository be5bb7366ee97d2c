# Method card of the leaderboard entry shared-parts (leaderboard/SCHEMA.md)
name: shared-parts
method: shared-parts
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: add966b7a3e78b5949aaed86f726c7b6344180ee
licence: MIT
data:
- proxy-tasks
description: 'No-learning diagnostic: copy each agent body dimension from the expert dimension of the
  same name.'
