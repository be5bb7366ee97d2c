# Method card of the leaderboard entry if-m2 (leaderboard/SCHEMA.md)
name: if-m2-named
method: if
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/invariant_features.py
commit: b173f3e4c8f61b45c601a6081a8d8354d46ddc33
licence: MIT
data:
- proxy-tasks
description: 'Invariant feature space baseline (Gupta et al., 2017), reimplemented. Setting: M2.'
protocol: named
