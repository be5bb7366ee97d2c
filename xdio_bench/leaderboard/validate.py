"""Recompute an entry from its per-episode returns; accept it only if every figure follows.

An entry's results file claims scores; none of them is trusted. Every per-split score is
recomputed from the episode returns and the reference returns shipped *in the package* (pinned by
the package's manifest, whatever ``$XDIO_BENCH_DATA`` says); every run's dataset hashes are the
shipped ones for exactly the files that run reads; the BCO configuration is the one the settings
imply; (task, seed) keys are distinct; the summary is recomputed and a claimed one must match it.
Whether the method is an oracle (handed the agent's hidden demos) is decided by the benchmark:
the method's ``oracle`` attribute, resolved from the entry's ``method_spec``, and the runs'
``hidden_data`` record.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import xdio_bench
from xdio_bench.data.store import reference_digest, shipped_hashes, shipped_references, shipped_references_sha256
from xdio_bench.evaluation.anonymity import settings_protocol
from xdio_bench.evaluation.bco import check_overrides, task_config
from xdio_bench.evaluation.problem import dataset_keys
from xdio_bench.evaluation.results import normalise, summarise_runs
from xdio_bench.evaluation.scoring import normalised_score
from xdio_bench.leaderboard.schema import Card, EntryError, ResultsFile, check_name, parse_card, parse_results
from xdio_bench.tasks import TASKS, CrossDomainTask

# A ranked cell needs seeds 0..N-1 with N >= MIN_SEEDS (docs/specification.md §6's 10), none failed: a fixed seed
# set, so nobody can pick the best 10 of 30.
MIN_SEEDS = 10
DEFAULT_DEMOS, DEFAULT_PROXY = (None, 200), (None, 4)
REL_TOL, ABS_TOL = 1e-9, 1e-12


def _close(a: float | None, b: float | None) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return math.isclose(a, b, rel_tol=REL_TOL, abs_tol=ABS_TOL)


def tasks_by_id() -> dict[str, CrossDomainTask]:
    return {t.env_id: t for t in TASKS.values()}


@dataclass
class Entry:
    """A validated entry: its raw results, its card, and the figures recomputed from its runs."""

    name: str
    results: dict[str, Any]
    card: Card | None
    oracle: bool
    summary: dict[str, dict[str, Any]]  # task id -> recomputed statistics
    per_seed: dict[str, dict[int, list[float]]]  # task id -> seed -> per-split scores
    notes: list[str] = field(default_factory=list)

    @property
    def method(self) -> str:
        return self.results["method"]

    @property
    def settings(self) -> dict[str, Any]:
        return self.results["config"]["settings"]

    @property
    def protocol(self) -> str:
        """What the entry's methods were handed: ``anonymous`` (the ranked protocol) or ``named``
        (a track of its own; the ceilings and the oracle, privileged, always)."""
        return "named" if self.oracle else settings_protocol(self.settings)

    @property
    def default_setting(self) -> bool:
        """The protocol's own setting: every demo, every proxy task, plain BCO, no overrides."""
        s = self.settings
        return (
            s.get("num_demos") in DEFAULT_DEMOS
            and s.get("num_proxy") in DEFAULT_PROXY
            and not s.get("alpha_iterations")
            and not s.get("overrides")
        )

    @property
    def track(self) -> str:
        """``oracle`` (marked by the benchmark), else the card's ``zero-shot`` / ``adapted``."""
        if self.oracle:
            return "oracle"
        return self.card.track if self.card else "unknown"

    @property
    def variation(self) -> str:
        """What differs from the protocol's setting, e.g. ``K=5`` or ``overrides lr=...``."""
        s = self.settings
        parts = [
            f"{label}={s[key]}"
            for key, label in (("num_demos", "K"), ("num_proxy", "M"), ("alpha_iterations", "BCO(α)"))
            if s.get(key) not in (None, 0, 200) and not (key == "num_proxy" and s[key] == 4)
        ]
        if s.get("overrides"):
            parts.append("overrides " + ", ".join(f"{k}={v}" for k, v in sorted(s["overrides"].items())))
        return ", ".join(parts)

    def rank_status(self, task: str) -> str | None:
        """None if the (entry, task) cell is ranked, else why it is shown but not ranked (every
        reason, ``; ``-joined)."""
        return "; ".join(self.unranked_reasons(task).values()) or None

    def unranked_reasons(self, task: str) -> dict[str, str]:
        """Why the (entry, task) cell is not ranked, by kind (empty: ranked). ``unscored``,
        ``oracle`` and ``setting`` stand alone (the cell is in no ranked table); ``failed`` and
        ``seeds`` may come together, each with a mark of its own on the board. The seed set is
        that of the runs, failed or not, so one failed run is one reason, not also a missing seed."""
        row = self.summary.get(task)
        if row is None or "mean" not in row:
            return {"unscored": "no scored runs"}
        if self.oracle:
            return {"oracle": "oracle (hidden data or privileged physics)"}
        if not self.default_setting:
            return {"setting": "other settings"}
        reasons = {}
        if row["n_failed"]:
            reasons["failed"] = f"{row['n_failed']} failed run(s)"
        failed = {r["seed"] for r in self.results["runs"] if r["task"] == task and r["status"] == "failed"}
        seeds = sorted(set(self.per_seed.get(task, {})) | failed)
        if seeds != list(range(len(seeds))):
            reasons["seeds"] = "seeds are not 0..N-1"
        elif len(seeds) < MIN_SEEDS:
            reasons["seeds"] = f"{len(seeds)} seeds (ranking needs {MIN_SEEDS})"
        return reasons


def expected_bco(task: CrossDomainTask, settings: dict[str, Any], where: str = "") -> dict[str, Any]:
    """The BCO configuration that ``settings`` imply on ``task`` (JSON form); overrides checked
    as ``--config``'s are (known fields, each of its type and range)."""
    try:
        overrides = check_overrides(settings.get("overrides", {}), f"{where}: config.settings.overrides")
    except ValueError as e:
        raise EntryError(str(e)) from None
    config = task_config(task, **{"alpha_iterations": settings.get("alpha_iterations", 0), **overrides})
    return normalise(config.to_dict())


def method_is_oracle(method_spec: str, method: str, where: str) -> bool:
    """Resolve ``method_spec`` and read its ``oracle`` attribute (handed the hidden demos) or its
    ``privileged`` one (reads the domains' physics: a ceiling); its name must be ``method``."""
    import sys

    from xdio_bench.methods import reads_hidden_data, resolve_method

    top = method_spec.partition(":")[0].split(".")[0]
    if ":" in method_spec and top in sys.stdlib_module_names:
        # resolving imports the module: a results file must not make the validator import
        # `antigravity` or `os`; a method lives in a package of its own
        raise EntryError(f"{where}: method_spec {method_spec!r} names a standard-library module, not a method")
    try:
        resolved = resolve_method(method_spec)
    except Exception as e:  # the method's own import may raise anything: report, do not crash
        raise EntryError(
            f"{where}: method_spec {method_spec!r} cannot be resolved here "
            f"({type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}); install "
            "the method: the benchmark resolves it to tell oracles and to re-run it"
        ) from None
    if resolved.name != method:
        raise EntryError(
            f"{where}: method_spec {method_spec!r} resolves to method {resolved.name!r}, the file says {method!r}"
        )
    return reads_hidden_data(resolved)


def check_results(path: Path, raw: dict[str, Any], model: ResultsFile) -> Entry:
    """Every check past the shape; returns the entry (without card) or raises EntryError."""
    where = str(path)
    if model.provenance.package_version != xdio_bench.__version__:
        raise EntryError(
            f"{where}: provenance.package_version {model.provenance.package_version!r} is "
            f"not this benchmark's {xdio_bench.__version__!r}"
        )
    shipped = shipped_hashes()
    references = shipped_references()["tasks"]
    notes = []
    if model.provenance.references_sha256 != shipped_references_sha256():
        # Written against an earlier references.json (the file grows as tasks are added); it
        # stands only because every score below recomputes from the shipped references.
        notes.append("written against an earlier references.json; every score recomputes from the shipped one")
    for key, digest in model.dataset_hashes.items():
        if shipped.get(key) != digest:
            raise EntryError(f"{where}: dataset_hashes.{key} is not the dataset this benchmark ships")
    known = tasks_by_id()
    settings = raw["config"]["settings"]
    privileged = method_is_oracle(model.method_spec, model.method, where)
    seen: set[tuple[str, int]] = set()
    for i, run in enumerate(model.runs):
        at = f"{where}: runs.{i} ({run.task} seed {run.seed})"
        task = known.get(run.task)
        if task is None:
            raise EntryError(f"{where}: runs.{i}.task {run.task!r} is not a task of this benchmark")
        if run.task not in references:
            raise EntryError(f"{where}: runs.{i}: the package ships no reference returns for {run.task}")
        if run.method != model.method:
            raise EntryError(f"{at}: method {run.method!r} is not the file's {model.method!r}")
        if (run.task, run.seed) in seen:
            raise EntryError(f"{at}: duplicated run: {run.task} seed {run.seed} appears twice")
        seen.add((run.task, run.seed))
        if settings.get("num_proxy") is not None and settings["num_proxy"] > len(task.proxy):
            raise EntryError(
                f"{where}: config.settings.num_proxy {settings['num_proxy']} > {len(task.proxy)} on {run.task}"
            )
        if run.task not in raw["config"]["bco"]:
            raise EntryError(f"{where}: config.bco has no entry for {run.task}")
        bco = normalise(raw["config"]["bco"][run.task])
        want = expected_bco(task, settings, where)
        if bco != want:
            diff = sorted(k for k in set(bco) | set(want) if bco.get(k) != want.get(k))
            raise EntryError(
                f"{where}: config.bco.{run.task}.{diff[0]} is {bco.get(diff[0])!r}, but "
                f"config.settings imply {want.get(diff[0])!r} (settings must state every override)"
            )
        for key, digest in run.dataset_hashes.items():
            if shipped.get(key) != digest:
                raise EntryError(f"{at}: was built from a {key} that is not the one this benchmark ships (rerun it)")
        if run.references_sha256 is not None and run.references_sha256 != reference_digest(references[run.task]):
            raise EntryError(
                f"{at}: was scored with other reference returns (sha256 {run.references_sha256[:12]}…) "
                "than the ones this benchmark ships (an override data root?)"
            )
        handed = run.protocol or "named"  # runs before the field were handed the named problem
        if handed != settings_protocol(settings) and not (handed == "named" and privileged):
            raise EntryError(f"{at}: protocol {handed!r} is not the settings' {settings_protocol(settings)!r}")
        if run.protocol is not None and run.protocol_version is None:
            raise EntryError(f"{at}: protocol {run.protocol!r} without its protocol_version")
        if run.status != "ok":
            if not run.error:
                raise EntryError(f"{at}: status {run.status} without an error")
            continue
        missing = sorted(dataset_keys(task, run.seed, settings.get("num_proxy")) - set(run.dataset_hashes))
        if missing:
            raise EntryError(f"{at}: dataset_hashes lacks {missing[0]}, a file this run reads")
        unlisted = sorted(k for k in run.dataset_hashes if model.dataset_hashes.get(k) != run.dataset_hashes[k])
        if unlisted:
            raise EntryError(f"{where}: dataset_hashes lacks {unlisted[0]}, which run {run.task} seed {run.seed} read")
        if list(run.inference) != list(task.inference_splits) and set(run.inference) != set(task.inference_splits):
            raise EntryError(f"{at}: inference splits {sorted(run.inference)} are not {list(task.inference_splits)}")
        n_episodes = want["eval_episodes"]
        for split, row in run.inference.items():
            here = f"{at}: inference.{split}"
            if len(row.returns) != n_episodes or len(row.successes) != n_episodes:
                raise EntryError(
                    f"{here}: {len(row.returns)} returns and {len(row.successes)} successes, "
                    f"the configuration evaluates {n_episodes} episodes"
                )
            mean_return = float(np.mean(row.returns))
            ref = references[run.task][split]
            score = normalised_score(mean_return, ref["random"]["mean_return"], ref["expert"]["mean_return"])
            if not _close(row.mean_return, mean_return):
                raise EntryError(
                    f"{here}.mean_return {row.mean_return!r} is not the mean of its returns ({mean_return!r})"
                )
            if not _close(row.score, score):
                raise EntryError(
                    f"{here}.score {row.score!r} does not follow from its returns and the shipped "
                    f"reference returns ({score!r})"
                )
            if not _close(row.success_rate, float(np.mean(row.successes))):
                raise EntryError(
                    f"{here}.success_rate {row.success_rate!r} is not the rate of its successes "
                    f"({float(np.mean(row.successes))!r})"
                )
            if (row.progress is None) != (run.progress is None) or (row.progress is None) != (
                row.mean_progress is None
            ):
                raise EntryError(f"{here}: progress, mean_progress and the run's progress come together or not at all")
            if row.progress is not None:
                if len(row.progress) != n_episodes:
                    raise EntryError(
                        f"{here}: {len(row.progress)} progress values, the configuration "
                        f"evaluates {n_episodes} episodes"
                    )
                if not _close(row.mean_progress, float(np.mean(row.progress))):
                    raise EntryError(
                        f"{here}.mean_progress {row.mean_progress!r} is not the mean of its "
                        f"progress ({float(np.mean(row.progress))!r})"
                    )
        split_scores = [r.score for r in run.inference.values()]
        if not _close(run.score, float(np.mean(split_scores))):
            raise EntryError(f"{at}: score {run.score!r} is not the mean of its splits' scores")
        if not _close(run.success_rate, float(np.mean([r.success_rate for r in run.inference.values()]))):
            raise EntryError(f"{at}: success_rate {run.success_rate!r} is not the mean of its splits'")
        if run.progress is not None and not _close(
            run.progress, float(np.mean([r.mean_progress for r in run.inference.values()]))
        ):
            raise EntryError(f"{at}: progress {run.progress!r} is not the mean of its splits'")
    oracle = privileged
    if any(r.hidden_data for r in model.runs):
        oracle = True
    recomputed = summarise_runs(raw["runs"])
    # The board shows only recomputed figures; a file may omit its summary, but one it claims
    # must be the one its runs give.
    claimed = raw.get("summary") or {task_id: recomputed[task_id] for task_id in recomputed}
    for task_id in sorted(set(claimed) | set(recomputed)):
        if task_id not in recomputed:
            raise EntryError(f"{where}: summary.{task_id}: a summary row for a task with no runs")
        if task_id not in claimed:
            raise EntryError(f"{where}: summary lacks {task_id}, which has runs")
        unknown = sorted(set(claimed[task_id]) - set(recomputed[task_id]))
        if unknown:
            raise EntryError(f"{where}: summary.{task_id}.{unknown[0]}: not a figure the benchmark computes")
        for key, value in recomputed[task_id].items():
            if key.endswith("seconds"):
                continue  # timings: informative, machine-dependent, not a result
            got = claimed[task_id].get(key, "missing")
            ok = (
                got == value
                if isinstance(value, int) or value is None
                else isinstance(got, (int, float)) and _close(float(got), value)
            )
            if not ok:
                raise EntryError(
                    f"{where}: summary of {task_id} does not follow from its runs "
                    f"({key}: file says {got!r}, runs give {value!r})"
                )
    per_seed: dict[str, dict[int, list[float]]] = {}
    for r in raw["runs"]:
        if r["status"] == "ok":
            per_seed.setdefault(r["task"], {})[r["seed"]] = [s["score"] for s in r["inference"].values()]
    for task_id, row in recomputed.items():
        row["n_not_applicable"] = sum(
            1 for r in raw["runs"] if r["task"] == task_id and r["status"] == "not-applicable"
        )
        row["n_failed"] -= row["n_not_applicable"]
    return Entry(path.stem, raw, None, oracle, recomputed, per_seed, notes)


def validate(path: Path, card_path: Path | None = None, name: str | None = None) -> Entry:
    """Validate a results file (and its card): the entry, or EntryError with one line."""
    path = Path(path)
    raw, model = parse_results(path)
    entry = check_results(path, raw, model)
    entry.name = check_name(path.stem if name is None else name)
    if card_path is not None:
        card = parse_card(Path(card_path))
        if card.name != entry.name:
            raise EntryError(f"{card_path}: name: {card.name!r} is not the entry's name {entry.name!r}")
        if card.method != entry.method:
            raise EntryError(f"{card_path}: method: {card.method!r} is not the results' method {entry.method!r}")
        commit = (entry.results["provenance"].get("git_commit") or "").removesuffix("-dirty")
        if card.code_url.startswith("repo:") and not commit.startswith(card.commit):
            raise EntryError(
                f"{card_path}: commit: {card.commit!r} is not the commit this benchmark's code "
                f"ran at ({commit or 'none recorded'}); code in this repository is named by that commit"
            )
        entry.card = card
        if card.track == "oracle":
            entry.oracle = True  # the card says it reads hidden data: never ranked either way
        if card.protocol != entry.protocol:
            raise EntryError(
                f"{card_path}: protocol: {card.protocol!r}, but the entry's runs were handed the "
                f"{entry.protocol} problem"
            )
    return entry
