# Method card of the leaderboard entry self-demo-locomotion (leaderboard/SCHEMA.md)
name: self-demo-locomotion
method: self-demo
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 999563e11053f6f887e2c331d9c217d1c6b1e38f
licence: MIT
data:
- proxy-tasks
- hidden-agent-demos
description: 'Upper bound: BCO on the agent domain''s own hidden demos of the inference tasks (an oracle).'
protocol: named
