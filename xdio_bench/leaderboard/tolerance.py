"""Tolerance profiles on the board (docs/tolerance.md): ``leaderboard/tolerance/*.json``, checked and
recomputed as the entries are, and the Markdown section that shows them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from xdio_bench.leaderboard.board import refuse_symlink
from xdio_bench.leaderboard.validate import tasks_by_id

TOLERANCE_DIR = "tolerance"
UNRECORDED_PROFILE = (
    "° made before profiles recorded the datasets they read: the scores recompute from "
    "the returns, but which files gave them is not checked."
)


def tolerance(root: Path) -> tuple[dict[str, dict[str, Any]], dict[str, str]]:
    """The tolerance profiles under ``root/tolerance`` (``xdio-bench diagnose``): per task, each
    distortion's score (recomputed from its returns and the package's references), success and
    progress; and the files that are not valid profiles, with the reason."""
    from pydantic import ValidationError

    from xdio_bench._io import read_json
    from xdio_bench.evaluation.diagnose import profile_rows
    from xdio_bench.leaderboard.schema import Profile, one_line

    found: dict[str, dict[str, Any]] = {}
    invalid: dict[str, str] = {}
    for path in sorted((Path(root) / TOLERANCE_DIR).glob("*.json")):
        try:
            refuse_symlink(path)
            profile = _checked_profile(Profile.model_validate(read_json(path, strict=True)), path)
        except ValidationError as e:  # one line naming the field, as for an entry
            invalid[path.name] = one_line(path, e)
            continue
        except (ValueError, OSError) as e:
            invalid[path.name] = str(e).splitlines()[0]
            continue
        found[path.stem] = {
            "task": profile["task"],
            "splits": profile["splits"],
            "alpha": profile["config"]["alpha_iterations"],
            "datasets_recorded": profile["dataset_hashes"] is not None,
            "rows": {r["distortion"]: r for r in profile_rows(profile)},
        }
    return found, invalid


def _checked_profile(profile: Any, path: Path) -> dict[str, Any]:
    """A parsed profile as a dict, after the checks past its shape (one-line ValueError): a
    profile that records its datasets must have read the files the package ships."""
    from xdio_bench.data.store import shipped_hashes
    from xdio_bench.evaluation.diagnose import check_distortion, profile_dataset_keys

    task = tasks_by_id().get(profile.task)
    if task is None:
        raise ValueError(f"{path}: task {profile.task!r} is not a task of this benchmark")
    if profile.dataset_hashes is not None:
        missing = sorted(profile_dataset_keys(task, profile.seed) - set(profile.dataset_hashes))
        if missing:
            raise ValueError(f"{path}: dataset_hashes lacks {missing[0]}, a file the profile reads")
        shipped = shipped_hashes()
        for key, digest in sorted(profile.dataset_hashes.items()):
            if shipped.get(key) != digest:
                raise ValueError(f"{path}: was made on a {key} that is not the one this benchmark ships (rerun it)")
    for name, rows in profile.distortions.items():
        check_distortion(name)
        for split, row in rows.items():
            if split not in profile.splits or split not in task.inference_splits:
                raise ValueError(f"{path}: distortions.{name}.{split}: not an inference split of the profile")
            if not len(row.returns) == len(row.successes) == len(row.progress):
                raise ValueError(
                    f"{path}: distortions.{name}.{split}: returns, successes and progress differ in length"
                )
    return profile.model_dump()


def _tolerance_lines(root: Path) -> list[str]:
    from xdio_bench.evaluation.diagnose import DISTORTIONS

    found, invalid = tolerance(root)
    if not found and not invalid:
        return []
    lines = [
        "",
        "Tolerance (`xdio-bench diagnose TASK`, docs/tolerance.md): self-demo through the same BCO "
        "step with its demos distorted, seed 0 — how exact a map must be on each task. The last two "
        "columns hand BCO no expert data, only the agent's own proxy demos (turned by the arena's "
        "symmetry onto the inference task): learning-free maps over whole trajectories. Score "
        "(success).",
        "",
        "| profile | splits | " + " | ".join(DISTORTIONS) + " |",
        "|---|---|" + "---|" * len(DISTORTIONS),
    ]
    for name, p in found.items():
        cells = [
            f"{p['rows'][d]['score']:.2f} ({p['rows'][d]['success_rate']:.0%})" if d in p["rows"] else ""
            for d in DISTORTIONS
        ]
        splits = "all" if len(p["splits"]) > 1 else p["splits"][0]
        lines.append(f"| {name}{'' if p['datasets_recorded'] else ' °'} | {splits} | " + " | ".join(cells) + " |")
    if not all(p["datasets_recorded"] for p in found.values()):
        lines += ["", UNRECORDED_PROFILE]
    lines += [f"* invalid profile `{n}`: {why}" for n, why in invalid.items()]
    return lines
