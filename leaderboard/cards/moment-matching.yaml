# Method card of the leaderboard entry moment-matching (leaderboard/SCHEMA.md)
name: moment-matching
method: moment-matching
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 59c1b7610d0f7d0c2af7849fd869763365155663
licence: MIT
data:
- proxy-tasks
description: 'No-learning reference: per-dimension standardisation with the expert''s proxy moments, de-standardised
  with the agent''s.'
