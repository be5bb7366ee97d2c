# A check that a method runs end to end, in about a minute on two cores: tiny BCO budgets (its
# scores mean nothing; the leaderboard lists such entries apart, under their overrides).
name: smoke
description: "Smoke test: moment-matching on V-R2R, 8 seeds, tiny BCO budgets (scores mean nothing)"
groups:
  - methods: [moment-matching]
    tasks: [V-R2R]
    seeds: 8
    bco: {exploration_steps: 2000, inverse_steps: 300, policy_steps: 300, eval_episodes: 4}
