# Method card of the leaderboard entry xdio-no-adaptation (leaderboard/SCHEMA.md)
name: xdio-no-adaptation
method: xdio-no-adaptation
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Raychaudhuri, Paul, van Baar, Roy-Chowdhury (ICML 2021)'
code_url: repo:baselines/xdio.py
commit: 2feb4bdb6ca750ce4b81307d25e80c5788edf985
licence: MIT
data:
- proxy-tasks
description: xDIO without inference-task adaptation (Table 2's ablation).
protocol: anonymous
