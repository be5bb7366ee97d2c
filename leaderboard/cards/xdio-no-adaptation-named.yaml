# Method card of the leaderboard entry xdio-no-adaptation (leaderboard/SCHEMA.md)
name: xdio-no-adaptation-named
method: xdio-no-adaptation
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Raychaudhuri, Paul, van Baar, Roy-Chowdhury (ICML 2021)'
code_url: repo:baselines/xdio.py
commit: 13d0fdf1a1e6b8329c16dd0b71bde108a4caa58b
licence: MIT
data:
- proxy-tasks
description: xDIO without inference-task adaptation (Table 2's ablation).
protocol: named
