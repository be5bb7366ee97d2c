# Every leaderboard entry of leaderboard/results/: `xdio-bench collect STORE --suite paper
# --out leaderboard/results` builds them from a store.
name: paper
description: "Everything the leaderboard ships: table1, table2, figures, self-demo"
include: [table1, table2, figures, self-demo]
