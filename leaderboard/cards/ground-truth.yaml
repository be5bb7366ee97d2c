# Method card of the leaderboard entry ground-truth (leaderboard/SCHEMA.md)
name: ground-truth
method: ground-truth
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 2228124ac4f445967bcc644a3f6d20be5d50c5be
licence: MIT
data:
- privileged-physics
description: 'Ceiling: the exact kinematic map of the arm tasks whose two domains are one arm (V-R2R, V-R2W,
  VC-R2R, VC-R2W, D-R2R), read off both domains'' physics. Privileged: shown apart, never ranked.'
