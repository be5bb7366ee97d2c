# Method card of the leaderboard entry xdio (leaderboard/SCHEMA.md)
name: xdio
method: xdio
version: 0.1.0
authors:
- xdio_bench maintainers
- 'method: Raychaudhuri, Paul, van Baar, Roy-Chowdhury (ICML 2021)'
code_url: repo:baselines/xdio.py
commit: cbc1eccdcca3f47e139b72896f610e5e275243bb
licence: MIT
data:
- proxy-tasks
- expert-inference-states
description: 'The paper''s xDIO (Raychaudhuri et al., ICML 2021), reimplemented: adversarial latent alignment with
  mutual information, temporal position preservation and inference-task adaptation.'
protocol: anonymous
