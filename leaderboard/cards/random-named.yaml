# Method card of the leaderboard entry random (leaderboard/SCHEMA.md)
name: random-named
method: random
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 9f1afa1eda01b44b4a37414a6f2f5d16d1807c41
licence: MIT
data:
- proxy-tasks
description: 'Chance reference: a seeded random linear map between standardised body states.'
protocol: named
