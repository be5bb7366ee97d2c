# Method card of the leaderboard entry xdio-m3 (leaderboard/SCHEMA.md)
name: xdio-m3-named
method: xdio
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Raychaudhuri, Paul, van Baar, Roy-Chowdhury (ICML 2021)'
code_url: repo:baselines/xdio.py
commit: 9a13f8217346479209e1e593c428ee9cebe6e64a
licence: MIT
data:
- proxy-tasks
- expert-inference-states
description: 'The paper''s xDIO (Raychaudhuri et al., ICML 2021), reimplemented: adversarial latent alignment
  with mutual information, temporal position preservation and inference-task adaptation. Setting: M3.'
protocol: named
