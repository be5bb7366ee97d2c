# A check that a method runs end to end, in about a minute on two cores (`--workers 2`): small
# BCO budgets (its scores are not the protocol's; the leaderboard lists such entries apart,
# under their overrides). Also the grid that the 1-vs-2-worker speed-up was measured on.
name: smoke
description: "Smoke test: moment-matching on V-R2R, 8 seeds, small BCO budgets (not the protocol's scores)"
groups:
  - methods: [moment-matching]
    tasks: [V-R2R]
    seeds: 8
    bco: {exploration_steps: 5000, inverse_steps: 2000, policy_steps: 2000, eval_episodes: 10}
