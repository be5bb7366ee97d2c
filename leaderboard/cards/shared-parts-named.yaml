# Method card of the leaderboard entry shared-parts (leaderboard/SCHEMA.md)
name: shared-parts-named
method: shared-parts
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: c957c168f52c72764b60518cb0566fbc5410fdb5
licence: MIT
data:
- proxy-tasks
description: 'No-learning diagnostic: copy each agent body dimension from the expert dimension of the
  same name.'
protocol: named
