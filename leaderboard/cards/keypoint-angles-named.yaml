# Method card of the leaderboard entry keypoint-angles-named (leaderboard/SCHEMA.md)
name: keypoint-angles-named
method: keypoint-angles
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: cbc1eccdcca3f47e139b72896f610e5e275243bb
licence: MIT
data:
- proxy-tasks
description: 'Learning-free, named track: the camera keypoints read by name as a planar 2-link arm seen from its
  base (image angles), orientation by the elbow side, theta1 cut at the widest gap, moment-matched.'
protocol: named
