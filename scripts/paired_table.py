"""Paired differences A − B on every task the anonymous track ranks and on every dial level, as
Markdown tables (the numbers `xdio-bench report paired A B --task T` prints, one table a group):

    python scripts/paired_table.py A B [B ...]      e.g. python scripts/paired_table.py tcc xdio if

A cell is the mean per-seed difference over the seeds both entries hold, its 95 % bootstrap
interval and the seed count; "—" where the two share no seed. A B written `best:E1,E2,...` is,
in each column, whichever of those entries has the highest mean score there (named in the cell):
`best:cca,if,cyclegan` is the best paper baseline task by task. Reads leaderboard/results."""

import sys
from pathlib import Path

from xdio_bench.experiments.report import paired_difference, per_seed_scores
from xdio_bench.leaderboard import collect
from xdio_bench.tasks import DIALS, dial_labels, get_task

ROOT = Path(__file__).resolve().parents[1]
if len(sys.argv) < 3:
    sys.exit(__doc__)
a, others = sys.argv[1], sys.argv[2:]
board = collect(ROOT / "leaderboard")
ranked = [t for t, ok in board.verdicts("anonymous").items() if ok]
groups = {"ranked tasks": [(get_task(t).key, get_task(t).key) for t in ranked]}
groups |= {dial: list(zip(dial_labels(dial), DIALS[dial])) for dial in DIALS}
results = ROOT / "leaderboard" / "results"


def opponent(b: str, task: str) -> tuple[str, dict[int, float]]:
    """B's per-seed scores on a task; for `best:E1,E2,...` those of the entry with the best mean."""
    if not b.startswith("best:"):
        return b, per_seed_scores(results, b, task)
    held = {e: per_seed_scores(results, e, task) for e in b.removeprefix("best:").split(",")}
    held = {e: s for e, s in held.items() if s}
    if not held:
        return b, {}
    return max(held.items(), key=lambda item: sum(item[1].values()) / len(item[1]))


for title, columns in groups.items():
    print(f"\n{title}\n")
    print("| A − B | " + " | ".join(label for label, _ in columns) + " |")
    print("|---|" + "---|" * len(columns))
    for b in others:
        cells = []
        for _, task in columns:
            mine, (name, theirs) = per_seed_scores(results, a, task), opponent(b, task)
            if not set(mine) & set(theirs):
                cells.append("—")
                continue
            d = paired_difference(mine, theirs)
            named = f" vs {name}" if b.startswith("best:") else ""
            cells.append(f"{d['mean']:+.3f} [{d['ci_low']:+.3f}, {d['ci_high']:+.3f}] ({d['n_seeds']}){named}")
        print(f"| {a} − {b} | " + " | ".join(cells) + " |")
