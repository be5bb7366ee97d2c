# Method card of the leaderboard entry identity (leaderboard/SCHEMA.md)
name: identity-named
method: identity
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 94af28940b927c4e16a7922823a2810cc2bed63a
licence: MIT
data:
- proxy-tasks
description: 'No-learning reference: psi(s) = s.'
protocol: named
