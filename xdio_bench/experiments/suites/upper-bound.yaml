# self-demo: the agent's own hidden demos through the same pipeline (the score's upper bound), and
# ground-truth: the best state map known (the ceiling; privileged): exact on the arms, a regression
# on hidden time-aligned pairs on the v0 legs (3 seeds there: ~25 CPU-minutes a run), a lookup into
# hidden agent demos on the v1 legs (docs/headroom.md).
# Neither is a correspondence method, so `--method` leaves these groups out.
name: upper-bound
description: "self-demo at K = 200 on the reacher tasks and on the locomotion tasks, the ground-truth ceiling on every task (10 seeds; 3 on the legs)"
groups:
  - methods: [self-demo]
    tasks: [V-R2R, D-R2R, M-R2R, V-R2W, VC-R2R, VC-R2W]
    seeds: 10
    settings: [{num_demos: 200, protocol: named}]
    entry: self-demo-k200
    new_methods: false
  - methods: [self-demo]
    tasks: [M-A2A, M-A2C]
    seeds: 10
    settings: [{protocol: named}]
    entry: self-demo-locomotion
    new_methods: false
  - methods: [ground-truth]
    settings: [{protocol: named}]
    entry: ground-truth
    tasks: [V-R2R, V-R2W, VC-R2R, VC-R2W, D-R2R, M-R2R]
    seeds: 10
    new_methods: false
  - methods: [ground-truth]
    settings: [{protocol: named}]
    entry: ground-truth
    tasks: [M-A2A, M-A2C]
    seeds: 3
    new_methods: false
  - methods: [self-demo]
    tasks: [M-A2A-v1, M-A2C-v1]
    seeds: 10
    settings: [{protocol: named}]
    entry: self-demo-locomotion
    new_methods: false
  - methods: [ground-truth]
    settings: [{protocol: named}]
    entry: ground-truth
    tasks: [M-A2A-v1, M-A2C-v1]
    seeds: 10
    new_methods: false
