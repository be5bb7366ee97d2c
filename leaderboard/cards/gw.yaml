# Method card of the leaderboard entry gw (leaderboard/SCHEMA.md)
name: gw
method: gw
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Fickinger, Cohen, Russell, Amos (GWIL, "Cross-Domain Imitation Learning via Optimal Transport", ICLR 2022)'
code_url: repo:baselines/gw.py
commit: d20198028f68c5f4b0cad026c241b6020d3a5dc2
licence: MIT
data:
- proxy-tasks
description: 'Gromov-Wasserstein alignment (GWIL, Fickinger et al., ICLR 2022), reimplemented: entropic GW couplings
  (POT) between thinned expert and agent trajectories of each proxy task, pooled into state pairs by barycentric
  projection, the map fitted on those pairs (docs/baselines.md).'
protocol: anonymous
