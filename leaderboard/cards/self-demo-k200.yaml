# Method card of the leaderboard entry self-demo-k200 (leaderboard/SCHEMA.md)
name: self-demo-k200
method: self-demo
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 94af28940b927c4e16a7922823a2810cc2bed63a
licence: MIT
data:
- proxy-tasks
- hidden-agent-demos
description: 'Upper bound: BCO on the agent domain''s own hidden demos of the inference tasks (an oracle).'
protocol: named
