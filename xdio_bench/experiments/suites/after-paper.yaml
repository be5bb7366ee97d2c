# The methods that came after the paper (docs/baselines.md) on every task the anonymous track
# ranks (docs/headroom.md), 10 seeds, anonymous protocol. Their dial curves come from
# `xdio-bench sweep --suite dials --method gw --method tcc`.
name: after-paper
description: "GW and TCC, the methods after the paper, on every task the anonymous track ranks, 10 seeds"
groups:
  - methods: [kind:later]  # gw, tcc (xdio_bench/entries.py)
    tasks: [D-R2R, V-R2R, V-R2W, VC-R2R, VC-R2W, M-R2R, M-A2A-v1, M-A2C-v1]
    seeds: 10
