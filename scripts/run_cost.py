"""Cost of one reference run, split by phase, and its per-episode returns (for bit-identity checks).

Not part of the product: a measurement tool for docs/sweeps.md ("Where a run's time goes").

    python scripts/run_cost.py METHOD TASK [--seed S] [--out returns.json] [--profile prof.txt]
    python scripts/run_cost.py --compare a.json b.json      # every per-episode return, bit for bit

``--tree DIR`` measures another checkout of the project (e.g. ``git archive <commit>`` unpacked
in DIR) with this environment: its ``xdio_bench`` and ``baselines`` are imported instead of the
installed (editable) ones, so before and after run on one machine in one sitting.

Phases are timed by wrapping the protocol's functions in this process only (the package is not
changed): ``fit_map`` (the method's own fit), ``explore`` (random exploration), the inverse
model's fit, the BC fits, evaluation, and the rest. ``--profile`` adds cProfile (which slows
Python-heavy code, so use the timers for ratios and the profile for where).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import pstats
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from typing import Any

TIMES: dict[str, float] = defaultdict(float)


def _timed(name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            TIMES[name] += time.perf_counter() - start

    return wrapper


def measure(
    method_spec: str, task: str, seed: int, profile: str | None, inverse_store: str | None = None
) -> dict[str, Any]:
    t0 = time.perf_counter()
    import torch  # noqa: F401  (imports are a phase of their own)

    import xdio_bench.evaluation.bco as bco
    import xdio_bench.evaluation.protocol as protocol
    from xdio_bench.methods import resolve_method

    TIMES["imports"] = time.perf_counter() - t0

    protocol.fit_map = _timed("method fit", protocol.fit_map)
    protocol.explore = _timed("exploration", protocol.explore)
    protocol.fit_inverse_model = _timed("inverse model fit", protocol.fit_inverse_model)
    bco.behavioural_cloning = _timed("BC fits", bco.behavioural_cloning)
    protocol.evaluate_policy = _timed("evaluation", protocol.evaluate_policy)
    if hasattr(protocol, "stored_inverse_model"):  # after the inverse-model store exists
        protocol.stored_inverse_model = _timed("inverse model (store)", protocol.stored_inverse_model)
    if inverse_store:
        protocol.use_inverse_store(inverse_store)

    method = resolve_method(method_spec)
    profiler = cProfile.Profile() if profile else None
    start = time.perf_counter()
    if profiler:
        profiler.enable()
    result = protocol.run(method, task, seed)
    if profiler:
        profiler.disable()
        text = io.StringIO()
        pstats.Stats(profiler, stream=text).sort_stats("tottime").print_stats(30)
        with open(profile, "w") as f:
            f.write(text.getvalue())
    total = time.perf_counter() - start
    inner = sum(v for k, v in TIMES.items() if k != "imports")
    TIMES["rest of run()"] = total - inner
    import xdio_bench

    return {
        "method": method_spec,
        "package": xdio_bench.__file__,
        "task": task,
        "seed": seed,
        "status": result.status,
        "error": result.error,
        "run_seconds": total,
        "phases": dict(TIMES),
        "returns": {s: r["returns"] for s, r in result.inference.items()},
        "score": result.score,
    }


def compare(a: str, b: str) -> int:
    ra, rb = (json.load(open(p))["returns"] for p in (a, b))
    same = ra == rb  # JSON floats round-trip exactly: == is bit-identity
    n = sum(len(v) for v in ra.values())
    print(f"{a} vs {b}: {n} episodes, {'bit-identical' if same else 'DIFFERENT'}")
    return 0 if same else 1


def use_tree(tree: str) -> None:
    """Import ``xdio_bench`` / ``xdio_baselines`` from the checkout ``tree``, not the installed one."""
    import importlib.machinery
    import pathlib
    import tempfile

    root = pathlib.Path(tree).resolve()
    links = pathlib.Path(tempfile.mkdtemp(prefix="run_cost_tree_"))
    (links / "xdio_bench").symlink_to(root / "xdio_bench")
    (links / "xdio_baselines").symlink_to(root / "baselines")
    # an editable install's finder sits before sys.path's own; drop it for these two packages
    sys.meta_path[:] = [
        f
        for f in sys.meta_path
        if "editable" not in getattr(f, "__module__", "")
        and "editable" not in type(f).__name__.lower()
        or f is importlib.machinery.PathFinder
    ]
    sys.path.insert(0, str(links))


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--tree")
    p.add_argument("--inverse-store", help="load / store inverse models here (as a sweep does)")
    p.add_argument("method", nargs="?")
    p.add_argument("task", nargs="?")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out")
    p.add_argument("--profile")
    p.add_argument("--compare", nargs=2)
    args = p.parse_args()
    if args.tree:
        use_tree(args.tree)
    if args.compare:
        return compare(*args.compare)
    out = measure(args.method, args.task, args.seed, args.profile, args.inverse_store)
    phases = ", ".join(f"{k} {v:.1f}" for k, v in out["phases"].items())
    print(f"{args.method} {args.task} seed {args.seed}: {out['run_seconds']:.1f} s ({phases}); score {out['score']}")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
