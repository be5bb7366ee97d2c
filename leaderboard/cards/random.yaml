# Method card of the leaderboard entry random (leaderboard/SCHEMA.md)
name: random
method: random
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 44884a6e740b75db47123526fd8d1bd2c19829da
licence: MIT
data:
- proxy-tasks
description: 'Chance reference: a seeded random linear map between standardised body states.'
protocol: anonymous
