# Method card of the leaderboard entry cyclegan (leaderboard/SCHEMA.md)
name: cyclegan-named
method: cyclegan
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:baselines/cyclegan.py
commit: dfefe98df58c63746621d6a578e5232fce54e0b9
licence: MIT
data:
- proxy-tasks
description: 'CycleGAN-style cycle-consistent map baseline: xDIO''s code without MI, temporal position
  or adaptation.'
protocol: named
