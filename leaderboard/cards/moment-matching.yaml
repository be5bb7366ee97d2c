# Method card of the leaderboard entry moment-matching (leaderboard/SCHEMA.md)
name: moment-matching
method: moment-matching
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: c59294ac21bc454daa29ea1fe817a4da4495cb18
licence: MIT
data:
- proxy-tasks
description: 'No-learning reference: per-dimension standardisation with the expert''s proxy moments, de-standardised
  with the agent''s.'
protocol: anonymous
