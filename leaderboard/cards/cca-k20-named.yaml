# Method card of the leaderboard entry cca-k20 (leaderboard/SCHEMA.md)
name: cca-k20-named
method: cca
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cca.py
commit: f6017f4e44efc4afdcae9e2cada18844895d884d
licence: MIT
data:
- proxy-tasks
description: 'Canonical correlation analysis baseline (paper''s CCA), reimplemented. Setting: K20.'
protocol: named
