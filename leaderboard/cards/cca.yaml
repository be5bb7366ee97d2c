# Method card of the leaderboard entry cca (leaderboard/SCHEMA.md)
name: cca
method: cca
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cca.py
commit: 05dfaa16cd01ca8a7481317b750fd23354b68fdd
licence: MIT
data:
- proxy-tasks
description: Canonical correlation analysis baseline (paper's CCA), reimplemented.
protocol: anonymous
