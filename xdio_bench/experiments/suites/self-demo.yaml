# The self-demo tables of docs/results.md. D-R2R and M-R2R share V-R2R's agent domain, hidden
# demos and seeds, so their self-demo runs at K = 20 and 5 would be identical to V-R2R's.
name: self-demo
description: "self-demo vs K: the upper bound (K = 200, locomotion) and K = 20, 5 on V-R2R, V-R2W (5 seeds)"
include: [upper-bound]
# self-demo is handed the named problem whatever the protocol (an oracle): its entries are named.
groups:
  - methods: [self-demo]
    tasks: [V-R2R, V-R2W]
    seeds: 5
    settings: [{num_demos: 20, protocol: named}]
    entry: self-demo-k20
    new_methods: false
  - methods: [self-demo]
    tasks: [V-R2R, V-R2W]
    seeds: 5
    settings: [{num_demos: 5, protocol: named}]
    entry: self-demo-k5
    new_methods: false
