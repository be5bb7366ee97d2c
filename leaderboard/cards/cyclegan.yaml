# Method card of the leaderboard entry cyclegan (leaderboard/SCHEMA.md)
name: cyclegan
method: cyclegan
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cyclegan.py
commit: 0077897c17f320b6d8804993a91275fe518ad0a3
licence: MIT
data:
- proxy-tasks
description: 'CycleGAN-style cycle-consistent map baseline: xDIO''s code without MI, temporal position
  or adaptation.'
protocol: anonymous
