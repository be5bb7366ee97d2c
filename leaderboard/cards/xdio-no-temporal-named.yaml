# Method card of the leaderboard entry xdio-no-temporal (leaderboard/SCHEMA.md)
name: xdio-no-temporal-named
method: xdio-no-temporal
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Raychaudhuri, Paul, van Baar, Roy-Chowdhury (ICML 2021)'
code_url: repo:baselines/xdio.py
commit: 98ad193c86176cb50b02e3faf1a3c31380238191
licence: MIT
data:
- proxy-tasks
- expert-inference-states
description: xDIO without temporal position preservation (Table 2's ablation).
protocol: named
