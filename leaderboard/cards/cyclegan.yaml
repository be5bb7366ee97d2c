# Method card of the leaderboard entry cyclegan (leaderboard/SCHEMA.md)
name: cyclegan
method: cyclegan
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cyclegan.py
commit: e3fbf9126dd2a6251e0e2ac7dac70684335abb86
licence: MIT
data:
- proxy-tasks
description: 'CycleGAN-style cycle-consistent map baseline: xDIO''s code without MI, temporal position
  or adaptation.'
