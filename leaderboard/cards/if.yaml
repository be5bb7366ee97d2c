# Method card of the leaderboard entry if (leaderboard/SCHEMA.md)
name: if
method: if
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/invariant_features.py
commit: c59294ac21bc454daa29ea1fe817a4da4495cb18
licence: MIT
data:
- proxy-tasks
description: Invariant feature space baseline (Gupta et al., 2017), reimplemented.
protocol: anonymous
