# self-demo: the agent's own hidden demos through the same pipeline (the score's upper bound), and
# ground-truth: the exact state map where the two domains are one arm (the ceiling; privileged).
# Neither is a correspondence method, so `--method` leaves these groups out.
name: upper-bound
description: "self-demo at K = 200 on the reacher tasks and on the locomotion tasks, the ground-truth ceiling on the arm tasks, 10 seeds"
groups:
  - methods: [self-demo]
    tasks: [V-R2R, D-R2R, M-R2R, V-R2W, VC-R2R, VC-R2W]
    seeds: 10
    settings: [{num_demos: 200}]
    entry: self-demo-k200
    new_methods: false
  - methods: [self-demo]
    tasks: [M-A2A, M-A2C]
    seeds: 10
    entry: self-demo-locomotion
    new_methods: false
  - methods: [ground-truth]
    tasks: [V-R2R, V-R2W, VC-R2R, VC-R2W, D-R2R, M-R2R]
    seeds: 10
    new_methods: false
