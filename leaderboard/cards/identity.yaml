# Method card of the leaderboard entry identity (leaderboard/SCHEMA.md)
name: identity
method: identity
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: c59294ac21bc454daa29ea1fe817a4da4495cb18
licence: MIT
data:
- proxy-tasks
description: 'No-learning reference: psi(s) = s.'
protocol: anonymous
