# Method card of the leaderboard entry proxy-replay (leaderboard/SCHEMA.md)
name: proxy-replay-named
method: proxy-replay
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: 4ccae9e603af95902b179370416ef04890afe07d
licence: MIT
data:
- proxy-tasks
- expert-inference-states
description: 'No-learning reference of the named track: hand BCO the agent''s own proxy demos,
  turned by the arena''s rotational symmetry onto each expert demo''s start (on the arms: about the
  base, onto its goal) and stretched to its length. It solves a task whose inference behaviours are rigid images of proxy ones (the v0 legs)
  and must stay far below the ceiling where a task tests correspondence (docs/headroom.md).'
protocol: named
