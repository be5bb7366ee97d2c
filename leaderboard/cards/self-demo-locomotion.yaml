# Method card of the leaderboard entry self-demo-locomotion (leaderboard/SCHEMA.md)
name: self-demo-locomotion
method: self-demo
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 965b71dd3d3cade93523e8c5435486b8bfc22ea6
licence: MIT
data:
- proxy-tasks
- hidden-agent-demos
description: 'Upper bound: BCO on the agent domain''s own hidden demos of the inference tasks (an oracle).'
