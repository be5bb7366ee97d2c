# Method card of the leaderboard entry cca (leaderboard/SCHEMA.md)
name: cca
method: cca
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cca.py
commit: 44884a6e740b75db47123526fd8d1bd2c19829da
licence: MIT
data:
- proxy-tasks
description: Canonical correlation analysis baseline (paper's CCA), reimplemented.
protocol: anonymous
