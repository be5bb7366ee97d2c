# Method card of the leaderboard entry xdio-k5 (leaderboard/SCHEMA.md)
name: xdio-k5-named
method: xdio
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Raychaudhuri, Paul, van Baar, Roy-Chowdhury (ICML 2021)'
code_url: repo:baselines/xdio.py
commit: 4143818a0abf370d2151b43295a2ebde2150dc6e
licence: MIT
data:
- proxy-tasks
- expert-inference-states
description: 'The paper''s xDIO (Raychaudhuri et al., ICML 2021), reimplemented: adversarial latent alignment
  with mutual information, temporal position preservation and inference-task adaptation. Setting: K5.'
protocol: named
