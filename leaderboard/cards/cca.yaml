# Method card of the leaderboard entry cca (leaderboard/SCHEMA.md)
name: cca
method: cca
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cca.py
commit: cbc1eccdcca3f47e139b72896f610e5e275243bb
licence: MIT
data:
- proxy-tasks
description: Canonical correlation analysis baseline (paper's CCA), reimplemented.
protocol: anonymous
