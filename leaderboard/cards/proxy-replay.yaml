# Method card of the leaderboard entry proxy-replay (leaderboard/SCHEMA.md)
name: proxy-replay
method: proxy-replay
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 719f994fa5b28e5a51e7702fa03decb13e42b9f9
licence: MIT
data:
- proxy-tasks
- expert-inference-states
description: 'No-learning reference of the legged tasks: hand BCO the agent''s own proxy demos,
  turned by the arena''s rotational symmetry onto each expert demo''s start and stretched to its
  length. It solves a task whose inference behaviours are rigid images of proxy ones (the v0 legs)
  and must stay far below the ceiling where a task tests correspondence (docs/headroom.md).'
