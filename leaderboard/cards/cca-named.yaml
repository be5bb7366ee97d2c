# Method card of the leaderboard entry cca (leaderboard/SCHEMA.md)
name: cca-named
method: cca
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cca.py
commit: cc1eb33c61b364eb2cbae07323de1d64e7f58146
licence: MIT
data:
- proxy-tasks
description: Canonical correlation analysis baseline (paper's CCA), reimplemented.
protocol: named
