# Method card of the leaderboard entry joint-reading-named (leaderboard/SCHEMA.md)
name: joint-reading-named
method: joint-reading
version: 0.1.0
authors:
- xdio_bench maintainers
code_url: repo:xdio_bench/references.py
commit: c59294ac21bc454daa29ea1fe817a4da4495cb18
licence: MIT
data:
- proxy-tasks
description: 'Learning-free, named track: an N-link arm''s joints read by name onto a 2-link arm''s (shoulder =
  theta1, elbow = the sum of the distal joints, rates likewise), moment-matched to the agent''s proxy statistics.'
protocol: named
