"""A training run's candidates: each exported policy's quick evaluation (``evals.jsonl``), the
full evaluation of the best on the selection seeds, and the winner evaluated on the bar's seeds
and installed as ``xdio_bench/experts/weights/<policy>.safetensors`` (docs/experts_locomotion.md)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from xdio_bench._io import atomic_write_json, read_json, sha256_file
from xdio_bench.experts import evaluate_expert
from xdio_bench.experts.base import DEMO_NOISE_STD
from xdio_bench.experts.locomotion import load_expert, policy_body, shipped_weights, weights_path
from xdio_bench.seeding import EXPERT_EVALUATION_SEED, EXPERT_SELECTION_SEED
from xdio_bench.tasks import get_domain


def _evaluate_candidate(path: Path, policy: str, n_episodes: int, seed_base: int) -> dict[str, dict[str, float]]:
    """The per-task table of the policy in ``path`` as its body's noisy demonstrator (through its
    safety filter), on episodes ``seed_base + i``: a body's own policy on the tasks without a
    waypoint, which it was trained for; a route policy beside the body's own, on its route tasks."""
    body, route = policy_body(policy)
    spec = get_domain(body)
    tasks = [t for t, kw in spec.tasks.items() if (kw.get("via") is not None) == route]
    if route:
        expert = load_expert(shipped_weights(str(spec.expert.policy)), body, DEMO_NOISE_STD, route_path=path)
    else:
        expert = load_expert(path, body, DEMO_NOISE_STD)
    return evaluate_expert(body, n_episodes, tasks=tasks, expert=expert, seed_base=seed_base)


def _score(table: dict[str, dict[str, float]]) -> tuple[float, float]:
    """Rank candidates: worst-task success first, then mean success."""
    rates = [v["success_rate"] for v in table.values()]
    return (min(rates), float(np.mean(rates)))


def record_candidate(out: Path, path: Path, policy: str, quick_episodes: int) -> tuple[float, float]:
    """Quick-evaluate the candidate in ``path`` and append its scores to ``out/evals.jsonl``."""
    table = _evaluate_candidate(path, policy, quick_episodes, EXPERT_SELECTION_SEED)
    score = _score(table)
    row = {"steps": int(path.stem.split("_")[1]), "path": path.name, "min_success": score[0], "mean_success": score[1],
           "per_task": {k: v["success_rate"] for k, v in table.items()}}  # fmt: skip
    with open(out / "evals.jsonl", "a") as f:
        f.write(json.dumps(row) + "\n")
    return score


def select(
    policy: str,
    out_dir: str | Path | None = None,
    n_candidates: int = 2,
    n_episodes: int = 100,
    install: bool = True,
    log=print,
) -> dict[str, Any]:
    """Evaluate the best ``n_candidates`` by quick score in full (on the selection seeds,
    ``EXPERT_SELECTION_SEED + i``); evaluate the winner on the bar's seeds and install it in weights/."""
    out = Path(out_dir or Path("runs") / policy)
    evals = out / "evals.jsonl"
    rows = [json.loads(line) for line in open(evals)] if evals.exists() else []
    if not rows:
        raise ValueError(f"{evals}: no candidates to select from (train further, or `experts snapshot` one)")
    rows.sort(key=lambda r: (r["min_success"], r["mean_success"], r["steps"]), reverse=True)
    seen: set[str] = set()
    best: tuple[tuple[float, float], Path, dict[str, dict[str, float]]] | None = None
    for row in rows:
        if row["path"] in seen or len(seen) >= n_candidates:
            continue
        seen.add(row["path"])
        path = out / "candidates" / row["path"]
        table = _evaluate_candidate(path, policy, n_episodes, EXPERT_SELECTION_SEED)
        score = _score(table)
        log(f"[{policy}] full eval {row['path']}: min {score[0]:.2f} mean {score[1]:.3f}")
        if best is None or score > best[0]:
            best = (score, path, table)
    if best is None:
        raise ValueError(f"{n_candidates} candidates to evaluate: at least 1 is needed")
    score, path, selection_table = best
    table = _evaluate_candidate(
        path, policy, n_episodes, EXPERT_EVALUATION_SEED
    )  # the bar's seeds, untouched by the selection
    bar = _score(table)
    log(f"[{policy}] {path.name} on the bar's seeds: min {bar[0]:.2f} mean {bar[1]:.3f}")
    summary = {
        "candidate": path.name,
        "min_success": bar[0],
        "mean_success": bar[1],
        "per_task": table,
        "selection": {
            "seed": EXPERT_SELECTION_SEED,
            "min_success": score[0],
            "mean_success": score[1],
            "per_task": selection_table,
        },
    }
    atomic_write_json(out / "selected.json", summary)
    if install:
        weights_path(policy).parent.mkdir(parents=True, exist_ok=True)
        meta = read_json(path.with_suffix(".json"))
        meta["sha256"] = sha256_file(path)
        meta["evaluation"] = {
            "n_episodes": n_episodes,
            "noise_std": DEMO_NOISE_STD,
            "seed": EXPERT_EVALUATION_SEED,
            "per_task": table,
        }
        shutil.copyfile(path, weights_path(policy))
        atomic_write_json(weights_path(policy).with_suffix(".json"), meta)
        log(f"[{policy}] installed {path.name} -> {weights_path(policy)}")
    return summary
