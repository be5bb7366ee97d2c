# Method card of the leaderboard entry if (leaderboard/SCHEMA.md)
name: if
method: if
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/invariant_features.py
commit: 44884a6e740b75db47123526fd8d1bd2c19829da
licence: MIT
data:
- proxy-tasks
description: Invariant feature space baseline (Gupta et al., 2017), reimplemented.
protocol: anonymous
