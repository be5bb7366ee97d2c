# Method card of the leaderboard entry cca-k5 (leaderboard/SCHEMA.md)
name: cca-k5-named
method: cca
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cca.py
commit: 13b72cf6deecd074a658d37806614711d7535110
licence: MIT
data:
- proxy-tasks
description: 'Canonical correlation analysis baseline (paper''s CCA), reimplemented. Setting: K5.'
protocol: named
