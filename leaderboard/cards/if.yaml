# Method card of the leaderboard entry if (leaderboard/SCHEMA.md)
name: if
method: if
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/invariant_features.py
commit: 01e0a4a223816e6496298dbe565a8ec0a0e7b0bc
licence: MIT
data:
- proxy-tasks
description: Invariant feature space baseline (Gupta et al., 2017), reimplemented.
