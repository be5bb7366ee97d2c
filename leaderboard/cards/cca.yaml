# Method card of the leaderboard entry cca (leaderboard/SCHEMA.md)
name: cca
method: cca
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cca.py
commit: c59294ac21bc454daa29ea1fe817a4da4495cb18
licence: MIT
data:
- proxy-tasks
description: Canonical correlation analysis baseline (paper's CCA), reimplemented.
protocol: anonymous
