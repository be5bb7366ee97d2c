# Method card of the leaderboard entry identity (leaderboard/SCHEMA.md)
name: identity
method: identity
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 62543f77e22b8c962ac4c14c5052400b5b36905c
licence: MIT
data:
- proxy-tasks
description: 'No-learning reference: psi(s) = s.'
protocol: anonymous
