# Method card of the leaderboard entry if (leaderboard/SCHEMA.md)
name: if
method: if
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/invariant_features.py
commit: 05dfaa16cd01ca8a7481317b750fd23354b68fdd
licence: MIT
data:
- proxy-tasks
description: Invariant feature space baseline (Gupta et al., 2017), reimplemented.
protocol: anonymous
