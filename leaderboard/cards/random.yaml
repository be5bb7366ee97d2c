# Method card of the leaderboard entry random (leaderboard/SCHEMA.md)
name: random
method: random
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 7ccfb17678e58fbd01faac1175fbb84f20f1d6c8
licence: MIT
data:
- proxy-tasks
description: 'Chance reference: a seeded random linear map between standardised body states.'
