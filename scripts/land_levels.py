"""Land complete dial levels on the board (leaderboard/store/README.md, "Resuming and landing").

    python scripts/land_levels.py STORE LEVEL [LEVEL ...]

STORE is a run store a dials sweep filled (its runs/ folder); LEVEL a dial level every run of
which is in it (`M-R2R-N4`). In a temporary copy of STORE, the runs on the other dial levels are
dropped and the board's own runs are put in over any rerun of the same key (a run of a key the
board holds is the board's: docs/dials.md, "Level 3 and N3"); the suites `paper` and `dials` are
collected from it in both protocols, and every results file whose only change is runs added on
LEVELS replaces the board's, its card's commit set to the file's collecting commit. A file that
would lose a run or gain one elsewhere is named and left alone. Then rebuild what the board
shows: `xdio-bench leaderboard --out leaderboard/README.md && xdio-bench report`.
"""

import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

from xdio_bench.tasks import board_tasks, get_task

ROOT = Path(__file__).resolve().parents[1]
BOARD, CARDS = ROOT / "leaderboard" / "results", ROOT / "leaderboard" / "cards"


def _key(run: dict) -> str:
    return json.dumps(run, sort_keys=True)


def collect_levels(store: Path, levels: list[str], work: Path) -> list[Path]:
    """The results files of `paper` and `dials` from ``store`` with the dials cut to ``levels``."""
    shutil.copytree(store / "runs", work / "store" / "runs")
    keep = {t.key for t in board_tasks()} | set(levels)
    for folder in (work / "store" / "runs").glob("*/*"):
        if folder.name not in keep:
            shutil.rmtree(folder)
    subprocess.run(
        [
            "xdio-bench",
            "store-import",
            *map(str, sorted(BOARD.glob("*.json"))),
            "--store",
            str(work / "store"),
            "--overwrite",
        ],
        check=True,
    )
    suite = work / "land.yaml"
    suite.write_text(
        yaml.safe_dump(
            {"name": "land", "description": "paper and the dials", "include": ["paper", "dials"], "groups": []}
        )
    )
    for protocol in ("anonymous", "named"):
        subprocess.run(
            [
                "xdio-bench",
                "collect",
                str(work / "store"),
                "--suite",
                str(suite),
                "--protocol",
                protocol,
                "--out",
                str(work / protocol),
            ],
            check=True,
            stdout=subprocess.DEVNULL,
        )
    return sorted((work / "anonymous").glob("*.json")) + sorted((work / "named").glob("*.json"))


def missing_runs(store: Path, levels: list[str]) -> list[str]:
    """The dials suite's runs on ``levels`` that ``store`` lacks."""
    from xdio_bench.experiments.store import RunStore
    from xdio_bench.experiments.suites import expand, load_suite

    runs = RunStore(store)
    return [
        f"{u.method} {u.task} seed {u.seed}"
        for u in expand(load_suite("dials"), tasks=levels)
        if runs.get(u) is None and u.task not in {t.key for t in board_tasks()}
    ]


def main(store: Path, levels: list[str]) -> None:
    level_ids = {get_task(level).env_id for level in levels}
    if missing := missing_runs(store, levels):
        sys.exit(
            f"{len(missing)} run(s) of the dials suite on these levels are not in {store}, "
            f"e.g. {missing[0]}: land a level when it is complete"
        )
    with tempfile.TemporaryDirectory() as tmp:
        for new in collect_levels(store, [get_task(level).key for level in levels], Path(tmp)):
            old = BOARD / new.name
            if not old.exists():
                print(f"{new.stem}: not on the board (a new entry lands with its card, by hand)")
                continue
            built, shipped = json.loads(new.read_text()), json.loads(old.read_text())
            before, after = {_key(r) for r in shipped["runs"]}, {_key(r) for r in built["runs"]}
            added = [r for r in built["runs"] if _key(r) not in before]
            if lost := [r for r in shipped["runs"] if _key(r) not in after]:
                print(
                    f"{new.stem}: left alone, it would lose {len(lost)} run(s), "
                    f"e.g. {lost[0]['task']} seed {lost[0]['seed']}"
                )
                continue
            if elsewhere := [r for r in added if r["task"] not in level_ids]:
                print(f"{new.stem}: left alone, it would gain runs off these levels, e.g. {elsewhere[0]['task']}")
                continue
            if added:
                shutil.copy(new, old)
                card = CARDS / f"{new.stem}.yaml"
                commit = built["provenance"]["git_commit"]
                card.write_text(re.sub(r"^commit: [0-9a-f]{40}$", f"commit: {commit}", card.read_text(), flags=re.M))
                print(f"{new.stem}: +{len(added)} run(s)")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(Path(sys.argv[1]), sys.argv[2:])
