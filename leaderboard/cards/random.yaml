# Method card of the leaderboard entry random (leaderboard/SCHEMA.md)
name: random
method: random
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 44fcb38a6cb7f54e2dc622f265c161c3e9a4ce2c
licence: MIT
data:
- proxy-tasks
description: 'Chance reference: a seeded random linear map between standardised body states.'
