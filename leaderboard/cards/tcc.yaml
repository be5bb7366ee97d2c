# Method card of the leaderboard entry tcc (leaderboard/SCHEMA.md)
name: tcc
method: tcc
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Dwibedi, Aytar, Tompson, Sermanet, Zisserman (CVPR 2019); across embodiments: Zakka et al. (XIRL, CoRL 2021)'
code_url: repo:baselines/tcc.py
commit: ed5beb3549fad4130c5455f48c7da30765e1fc8d
licence: MIT
data:
- proxy-tasks
description: 'Temporal cycle-consistency (Dwibedi et al., CVPR 2019; XIRL, Zakka et al., CoRL 2021), reimplemented:
  per-domain encoders trained with the cycle-back regression loss on pairs of proxy trajectories of the same task,
  states paired by nearest neighbours in the embedding, the map fitted on those pairs (docs/baselines.md).'
protocol: anonymous
