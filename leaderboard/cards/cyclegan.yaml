# Method card of the leaderboard entry cyclegan (leaderboard/SCHEMA.md)
name: cyclegan
method: cyclegan
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cyclegan.py
commit: 01e0a4a223816e6496298dbe565a8ec0a0e7b0bc
licence: MIT
data:
- proxy-tasks
description: 'CycleGAN-style cycle-consistent map baseline: xDIO''s code without MI, temporal position
  or adaptation.'
