# Method card of the leaderboard entry cyclegan (leaderboard/SCHEMA.md)
name: cyclegan
method: cyclegan
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cyclegan.py
commit: add966b7a3e78b5949aaed86f726c7b6344180ee
licence: MIT
data:
- proxy-tasks
description: 'CycleGAN-style cycle-consistent map baseline: xDIO''s code without MI, temporal position
  or adaptation.'
