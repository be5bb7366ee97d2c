"""How an entry gets onto the board: ``xdio-bench submit`` validates a results file with its card
(every figure recomputed) and copies both in, refusing a name clash without ``--replace`` and runs
another entry already holds."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from xdio_bench._io import atomic_write_bytes
from xdio_bench.leaderboard.board import collect, paths, refuse_symlink
from xdio_bench.leaderboard.copies import shared_with
from xdio_bench.leaderboard.schema import EntryError, check_name, parse_card
from xdio_bench.leaderboard.validate import validate


@dataclass
class Submitted:
    target: Path
    card: Path
    replaced: str | None  # what the entry replaced, in words


def submit(
    results_file: Path, root: Path, card_file: Path | None = None, name: str | None = None, replace: bool = False
) -> Submitted:
    """Validate ``results_file`` with its card and copy both onto the board under ``name``
    (default: the card's name). An existing entry of that name is replaced only with
    ``replace``, and the outcome says what it was."""
    results_file, root = Path(results_file), Path(root)
    for given in (results_file, card_file):
        if given is not None:
            refuse_symlink(Path(given))
    if card_file is None:
        if name is None:
            raise EntryError("no method card: pass --card CARD.yaml (leaderboard/SCHEMA.md)")
        card_file = paths(root, name)[1]
        if not card_file.exists():
            raise EntryError(f"no method card for {name!r} on the board: pass --card CARD.yaml")
    card = parse_card(Path(card_file))
    name = check_name(card.name if name is None else name)
    target, card_target = paths(root, name)
    entry = validate(results_file, card_file, name)
    replaced = None
    if target.exists() or card_target.exists():
        if not replace:
            held = target if target.exists() else card_target
            raise EntryError(f"{held}: an entry named {name!r} exists; pass --replace to replace it")
        try:
            old = validate(target, None, name)
            replaced = (
                f"{name}: {old.method}, {len(old.results['runs'])} runs, created {old.results.get('created', '?')}"
            )
        except EntryError as e:
            replaced = f"{name}: an invalid entry ({e})"
    # One entry, one set of runs (leaderboard/copies.py): the entry it replaces aside, no other
    # entry may hold the same runs.
    shared = shared_with(entry, collect(root).entries, exclude=(name,))
    if shared:
        other, runs = next(iter(shared.items()))
        task, seed = runs[0]
        raise EntryError(
            f"{results_file}: {len(runs)} of its runs are the runs of the entry {other!r} "
            f"(first: {task} seed {seed}); one entry, one set of runs: resubmit that entry "
            f"with --name {other} --replace"
        )
    for path in (target, card_target):
        if path.resolve().parent != (root / path.parent.name).resolve():
            raise EntryError(f"{path}: outside the board {root}")  # cannot happen for a slug; belt and braces
    atomic_write_bytes(target, results_file.read_bytes())
    atomic_write_bytes(card_target, Path(card_file).read_bytes())
    del entry
    return Submitted(target, card_target, replaced)
