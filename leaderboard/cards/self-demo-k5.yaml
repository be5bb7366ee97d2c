# Method card of the leaderboard entry self-demo-k5 (leaderboard/SCHEMA.md)
name: self-demo-k5
method: self-demo
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: a5164c5ab9cd3b54826a156f4c4317a3c13cda71
licence: MIT
data:
- proxy-tasks
- hidden-agent-demos
description: 'Upper bound: BCO on the agent domain''s own hidden demos of the inference tasks (an oracle).
  Setting: K5.'
protocol: named
