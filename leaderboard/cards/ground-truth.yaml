# Method card of the leaderboard entry ground-truth (leaderboard/SCHEMA.md)
name: ground-truth
method: ground-truth
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/evaluation/ceilings.py
commit: cbc1eccdcca3f47e139b72896f610e5e275243bb
licence: MIT
data:
- privileged-physics
- hidden-agent-demos
description: 'Ceiling: the best state map known for each task, privileged (shown apart, never
  ranked). The arm tasks whose two domains are one arm (V-R2R, V-R2W, VC-R2R, VC-R2W, D-R2R): the
  exact kinematic map read off both domains'' physics. M-R2R: the fingertip-preserving map (forward
  kinematics of the 3-link arm, inverse kinematics of the 2-link one, on the elbow side of the
  agent''s proxy demos; velocities through the damped Jacobian). The v0 legs (M-A2A, M-A2C): an MLP
  fitted on hidden time-aligned pairs of every inference task; the v1 legs: each expert demo''s
  states looked up in a rank-paired hidden agent demo of the same task (docs/headroom.md). The
  dials (docs/dials.md): the camera levels'' exact map (every keypoint unprojected), the arm
  levels'' fingertip-preserving map for any number of links, the 2-link level''s identity.'
protocol: named
