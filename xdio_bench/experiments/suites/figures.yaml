# The paper's two figures on M-R2R: score vs inference demos K (200 is the main entry, in table1)
# and vs proxy tasks M (4 is the main entry).
name: figures
description: "The K and M figures: cca, if, xdio on M-R2R at K = 5, 20 and M = 1, 2, 3, 10 seeds"
groups:
  - methods: [cca, if, xdio]
    tasks: [M-R2R]
    seeds: 10
    settings: [{num_demos: 5}, {num_demos: 20}, {num_proxy: 1}, {num_proxy: 2}, {num_proxy: 3}]
