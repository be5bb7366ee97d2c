# Method card of the leaderboard entry cca (leaderboard/SCHEMA.md)
name: cca
method: cca
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cca.py
commit: add966b7a3e78b5949aaed86f726c7b6344180ee
licence: MIT
data:
- proxy-tasks
description: Canonical correlation analysis baseline (paper's CCA), reimplemented.
