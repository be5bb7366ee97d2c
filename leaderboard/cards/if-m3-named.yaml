# Method card of the leaderboard entry if-m3 (leaderboard/SCHEMA.md)
name: if-m3-named
method: if
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/invariant_features.py
commit: f6017f4e44efc4afdcae9e2cada18844895d884d
licence: MIT
data:
- proxy-tasks
description: 'Invariant feature space baseline (Gupta et al., 2017), reimplemented. Setting: M3.'
protocol: named
