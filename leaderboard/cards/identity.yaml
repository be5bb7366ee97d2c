# Method card of the leaderboard entry identity (leaderboard/SCHEMA.md)
name: identity
method: identity
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 44884a6e740b75db47123526fd8d1bd2c19829da
licence: MIT
data:
- proxy-tasks
description: 'No-learning reference: psi(s) = s.'
protocol: anonymous
