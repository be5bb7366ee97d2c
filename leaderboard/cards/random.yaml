# Method card of the leaderboard entry random (leaderboard/SCHEMA.md)
name: random
method: random
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 965b71dd3d3cade93523e8c5435486b8bfc22ea6
licence: MIT
data:
- proxy-tasks
description: 'Chance reference: a seeded random linear map between standardised body states.'
