"""What a suite still lacks in a run store, per task and method (leaderboard/store/README.md):

    python scripts/sweep_progress.py STORE [SUITE]      (SUITE: a shipped suite, default dials)

A unit counts as done when the store holds a run of it (current or stale alike)."""

import collections
import sys

from xdio_bench.experiments.store import RunStore
from xdio_bench.experiments.suites import expand, load_suite

if len(sys.argv) not in (2, 3):
    sys.exit(__doc__)
store = RunStore(sys.argv[1])
units = expand(load_suite(sys.argv[2] if len(sys.argv) == 3 else "dials"))
total, missing = collections.Counter(), collections.defaultdict(collections.Counter)
for unit in units:
    total[unit.task] += 1
    if store.get(unit) is None:
        missing[unit.task][unit.method] += 1
for task, n in total.items():
    left = missing[task]
    print(
        f"{task:12s} {sum(left.values()):4d} of {n:4d} left  " + ", ".join(f"{m} {k}" for m, k in sorted(left.items()))
    )
print(f"{sum(sum(c.values()) for c in missing.values())} of {len(units)} runs left")
