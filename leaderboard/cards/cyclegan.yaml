# Method card of the leaderboard entry cyclegan (leaderboard/SCHEMA.md)
name: cyclegan
method: cyclegan
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cyclegan.py
commit: cbc1eccdcca3f47e139b72896f610e5e275243bb
licence: MIT
data:
- proxy-tasks
description: 'CycleGAN-style cycle-consistent map baseline: xDIO''s code without MI, temporal position
  or adaptation.'
protocol: anonymous
