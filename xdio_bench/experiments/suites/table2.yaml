name: table2
description: "Table 2: xDIO's ablations on M-R2R (the reacher task no-learning references do not solve), 10 seeds"
groups:
  - methods: [xdio-no-adaptation, xdio-no-mi, xdio-no-temporal]
    tasks: [M-R2R]
    seeds: 10
