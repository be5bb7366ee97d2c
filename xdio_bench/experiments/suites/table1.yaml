# Table 1 (docs/specification.md §6): every entry on every task it was run on, 10 seeds; the self-demo upper bound
# comes from the upper-bound suite.
name: table1
description: "Table 1: references on the arms, the paper's baselines on all eight v0 tasks and the two v1 legged tasks, shared-parts on M-A2A, the v1 legs' learning-free references, self-demo, the ground-truth ceiling"
include: [upper-bound]
groups:
  - description: no-learning references on the reacher tasks
    methods: [identity, moment-matching, random]
    tasks: [V-R2R, V-R2W, VC-R2R, VC-R2W, D-R2R, M-R2R]
    seeds: 10
  - description: the paper's method and baselines on its six tasks, the two camera tasks and the two v1 legged tasks
    methods: [kind:paper]  # xdio, cca, if, cyclegan (xdio_bench/entries.py)
    tasks: [V-R2R, V-R2W, VC-R2R, VC-R2W, D-R2R, M-R2R, M-A2A, M-A2C, M-A2A-v1, M-A2C-v1]
    seeds: 10
  - description: "copy the dimensions both bodies name alike (only the two ants share names); named track"
    methods: [shared-parts]
    tasks: [M-A2A, M-A2A-v1]
    seeds: 10
    settings: [{protocol: named}]
    new_methods: false
  - description: the named track's learning-free maps that read state names and the task id (docs/headroom.md)
    methods: [keypoint-geometry, keypoint-angles]
    tasks: [VC-R2R, VC-R2W]
    seeds: 10
    settings: [{protocol: named}]
    new_methods: false
  - methods: [joint-reading]
    tasks: [M-R2R]
    seeds: 10
    settings: [{protocol: named}]
    new_methods: false
  - description: the learning-free references of the v1 legged tasks (docs/headroom.md)
    methods: [random]
    tasks: [M-A2A-v1, M-A2C-v1]
    seeds: 10
  - description: "proxy-replay reads the task id (the arena's symmetry, the arms' shared task layout): named track"
    methods: [proxy-replay]
    tasks: [V-R2R, V-R2W, VC-R2R, VC-R2W, D-R2R, M-R2R, M-A2A-v1, M-A2C-v1]
    seeds: 10
    settings: [{protocol: named}]
    new_methods: false
