# Method card of the leaderboard entry if (leaderboard/SCHEMA.md)
name: if
method: if
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/invariant_features.py
commit: eb70814de0e04919ecb5112334d3bb62c65ff20b
licence: MIT
data:
- proxy-tasks
description: Invariant feature space baseline (Gupta et al., 2017), reimplemented.
