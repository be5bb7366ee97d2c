# Method card of the leaderboard entry self-demo-k20 (leaderboard/SCHEMA.md)
name: self-demo-k20
method: self-demo
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 2344e366d6a37a924e01337777132a2dd9e76ba6
licence: MIT
data:
- proxy-tasks
- hidden-agent-demos
description: 'Upper bound: BCO on the agent domain''s own hidden demos of the inference tasks (an oracle).
  Setting: K20.'
protocol: named
