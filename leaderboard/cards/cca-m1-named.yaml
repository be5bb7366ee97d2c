# Method card of the leaderboard entry cca-m1 (leaderboard/SCHEMA.md)
name: cca-m1-named
method: cca
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cca.py
commit: b173f3e4c8f61b45c601a6081a8d8354d46ddc33
licence: MIT
data:
- proxy-tasks
description: 'Canonical correlation analysis baseline (paper''s CCA), reimplemented. Setting: M1.'
protocol: named
