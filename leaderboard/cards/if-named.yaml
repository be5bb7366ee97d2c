# Method card of the leaderboard entry if (leaderboard/SCHEMA.md)
name: if-named
method: if
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/invariant_features.py
commit: 9bd8ea4a8e5ca6482d2bed979c8d9da9dec2405c
licence: MIT
data:
- proxy-tasks
description: Invariant feature space baseline (Gupta et al., 2017), reimplemented.
protocol: named
