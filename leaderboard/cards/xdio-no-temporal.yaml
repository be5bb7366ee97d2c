# Method card of the leaderboard entry xdio-no-temporal (leaderboard/SCHEMA.md)
name: xdio-no-temporal
method: xdio-no-temporal
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Raychaudhuri, Paul, van Baar, Roy-Chowdhury (ICML 2021)'
code_url: repo:baselines/xdio.py
commit: 2feb4bdb6ca750ce4b81307d25e80c5788edf985
licence: MIT
data:
- proxy-tasks
- expert-inference-states
description: xDIO without temporal position preservation (Table 2's ablation).
protocol: anonymous
