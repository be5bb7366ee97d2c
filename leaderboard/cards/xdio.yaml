# Method card of the leaderboard entry xdio (leaderboard/SCHEMA.md)
name: xdio
method: xdio
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Raychaudhuri, Paul, van Baar, Roy-Chowdhury (ICML 2021)'
code_url: repo:baselines/xdio.py
commit: 4db73d5b2f45757f8eea9700c330d8ff5ee6e18d
licence: MIT
data:
- proxy-tasks
- expert-inference-states
description: 'The paper''s xDIO (Raychaudhuri et al., ICML 2021), reimplemented: adversarial latent alignment with
  mutual information, temporal position preservation and inference-task adaptation.'
protocol: anonymous
