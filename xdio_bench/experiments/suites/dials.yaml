# The dials (docs/dials.md): every level of the viewpoint dials (VC-R2R-L0 .. L6, VC-R2W-L0 .. L6;
# level 3 is VC-R2R / VC-R2W) and of the morphology dial (M-R2R-N2, M-R2R = 3 links, N4 .. N6).
# `sweep --suite dials --method M` runs a new method on every level (its curves); the reference
# groups (the ceiling, the learning-free maps) are left out then. Seeds: 10 where a run takes
# under two minutes here (docs/dials.md gives the costs), 5 where it does not (CycleGAN and xDIO
# on the camera levels, xDIO on the morphology levels).
name: dials
description: "Every level of the viewpoint and morphology dials — the ceiling, random, the learning-free maps of each track, the paper's four methods"
groups:
  - description: "the ceiling (privileged, the exact map), every level"
    methods: [ground-truth]
    tasks: [VC-R2R-L0, VC-R2R-L1, VC-R2R-L2, VC-R2R, VC-R2R-L4, VC-R2R-L5, VC-R2R-L6,
            VC-R2W-L0, VC-R2W-L1, VC-R2W-L2, VC-R2W, VC-R2W-L4, VC-R2W-L5, VC-R2W-L6,
            M-R2R-N2, M-R2R, M-R2R-N4, M-R2R-N5, M-R2R-N6]
    seeds: 10
    settings: [{protocol: named}]
    entry: ground-truth
    new_methods: false
  - description: the chance reference and the ranked track's learning-free maps
    methods: [random]
    tasks: [VC-R2R-L0, VC-R2R-L1, VC-R2R-L2, VC-R2R, VC-R2R-L4, VC-R2R-L5, VC-R2R-L6,
            VC-R2W-L0, VC-R2W-L1, VC-R2W-L2, VC-R2W, VC-R2W-L4, VC-R2W-L5, VC-R2W-L6,
            M-R2R-N2, M-R2R, M-R2R-N4, M-R2R-N5, M-R2R-N6]
    seeds: 10
    new_methods: false
  - description: "the morphology dial's 2-link level has matching dimensions: identity and moment matching apply"
    methods: [identity, moment-matching]
    tasks: [M-R2R-N2]
    seeds: 10
    new_methods: false
  - description: "the named track's learning-free maps: the camera's keypoint geometry (exact straight down)"
    methods: [keypoint-geometry, keypoint-angles]
    tasks: [VC-R2R-L0, VC-R2R-L1, VC-R2R-L2, VC-R2R, VC-R2R-L4, VC-R2R-L5, VC-R2R-L6,
            VC-R2W-L0, VC-R2W-L1, VC-R2W-L2, VC-R2W, VC-R2W-L4, VC-R2W-L5, VC-R2W-L6]
    seeds: 10
    settings: [{protocol: named}]
    new_methods: false
  - description: "the named track's joint reading (the agent's elbow the sum of the expert's distal joints)"
    methods: [joint-reading]
    tasks: [M-R2R-N2, M-R2R, M-R2R-N4, M-R2R-N5, M-R2R-N6]
    seeds: 10
    settings: [{protocol: named}]
    new_methods: false
  - description: the paper's methods where a run takes under two minutes
    methods: [cca, if]
    tasks: [VC-R2R-L0, VC-R2R-L1, VC-R2R-L2, VC-R2R, VC-R2R-L4, VC-R2R-L5, VC-R2R-L6,
            VC-R2W-L0, VC-R2W-L1, VC-R2W-L2, VC-R2W, VC-R2W-L4, VC-R2W-L5, VC-R2W-L6,
            M-R2R-N2, M-R2R, M-R2R-N4, M-R2R-N5, M-R2R-N6]
    seeds: 10
  - methods: [cyclegan]
    tasks: [M-R2R-N2, M-R2R, M-R2R-N4, M-R2R-N5, M-R2R-N6]
    seeds: 10
  - description: "xDIO on the morphology levels (4-5 minutes a run here; M-R2R's 10 seeds are the board's)"
    methods: [xdio]
    tasks: [M-R2R-N2, M-R2R-N4, M-R2R-N5, M-R2R-N6]
    seeds: 5
  - description: xDIO and CycleGAN on the camera levels (3-4 minutes a run here)
    methods: [xdio, cyclegan]
    tasks: [VC-R2R-L0, VC-R2R-L1, VC-R2R-L2, VC-R2R, VC-R2R-L4, VC-R2R-L5, VC-R2R-L6,
            VC-R2W-L0, VC-R2W-L1, VC-R2W-L2, VC-R2W, VC-R2W-L4, VC-R2W-L5, VC-R2W-L6]
    seeds: 5
