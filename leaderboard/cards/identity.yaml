# Method card of the leaderboard entry identity (leaderboard/SCHEMA.md)
name: identity
method: identity
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: d5c04b5e9bb0c7581a5fb89932f0ab2a63b96fe4
licence: MIT
data:
- proxy-tasks
description: 'No-learning reference: psi(s) = s.'
