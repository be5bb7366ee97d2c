# Method card of the leaderboard entry xdio-no-mi (leaderboard/SCHEMA.md)
name: xdio-no-mi
method: xdio-no-mi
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
description: xDIO without the mutual-information term (Table 2's ablation).
protocol: anonymous
