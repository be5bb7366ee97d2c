# Method card of the leaderboard entry self-demo-locomotion (leaderboard/SCHEMA.md)
name: self-demo-locomotion
method: self-demo
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 02679559487d4408efcb3882c98d240535b16cae
licence: MIT
data:
- proxy-tasks
- hidden-agent-demos
description: 'Upper bound: BCO on the agent domain''s own hidden demos of the inference tasks (an oracle).'
