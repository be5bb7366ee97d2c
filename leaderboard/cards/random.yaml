# Method card of the leaderboard entry random (leaderboard/SCHEMA.md)
name: random
method: random
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: cbc1eccdcca3f47e139b72896f610e5e275243bb
licence: MIT
data:
- proxy-tasks
description: 'Chance reference: a seeded random linear map between standardised body states.'
protocol: anonymous
