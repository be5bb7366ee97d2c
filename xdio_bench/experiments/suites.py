"""Experiment grids as data: a *suite* is a YAML file of groups, each a product of methods ×
tasks × seeds × settings, expanded into :class:`Unit` s (one run each).

The paper's grids ship as package data (``suites/*.yaml``); a user's grid is a YAML file of the
same schema. ``--method`` replaces the methods of every group that takes new methods, so
``sweep --suite table1 --method my_pkg.mod:Mine`` runs the paper's tasks, seeds and settings for
a new method.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, get_args

import yaml
from pydantic import BaseModel, ConfigDict, Field, StrictInt, ValidationError, field_validator

from xdio_bench import entries
from xdio_bench._io import sha256_bytes, sha256_json
from xdio_bench.evaluation.anonymity import file_suffix, protocol_setting, settings_protocol
from xdio_bench.evaluation.config import yaml_problem

SUITES_DIR = Path(__file__).resolve().parent / "suites"


class SuiteError(ValueError):
    """A suite that does not exist, is not readable YAML, or does not follow the schema."""


class Setting(BaseModel):
    """One protocol setting: inference demos K, proxy tasks M, BCO(α) rounds. Strict integers,
    as BCO settings are: "5", 5.0 and true are refused, not coerced."""

    model_config = ConfigDict(extra="forbid")
    num_demos: StrictInt | None = Field(None, ge=1)  # at most the task's demos a file: checked in make_unit
    num_proxy: StrictInt | None = Field(None, ge=1, le=4)
    alpha_iterations: StrictInt = Field(0, ge=0)
    protocol: Literal["anonymous", "named"] = "anonymous"  # what the method is handed


class Group(BaseModel):
    """methods × tasks × seeds × settings, with optional BCO overrides and an entry-name template
    (``{method}``: the method spec with ':' as '.'; ``{suffix}``: -k<K>, -m<M>, -alpha<N>)."""

    model_config = ConfigDict(extra="forbid")
    description: str = ""
    methods: list[str] = Field(min_length=1)
    tasks: Literal["all"] | list[str] = "all"
    seeds: StrictInt | list[StrictInt] = 10
    settings: list[Setting] = Field(default_factory=lambda: [Setting()], min_length=1)
    bco: dict[str, Any] = Field(default_factory=dict)
    entry: str = "{method}{suffix}"
    new_methods: bool = True  # False: a reference group (self-demo) that --method leaves out

    @field_validator("methods")
    @classmethod
    def _methods(cls, v: list[str]) -> list[str]:
        """``kind:K`` stands for every entry of kind K in xdio_bench/entries.py, in its order
        (``kind:paper`` is xdio, cca, if, cyclegan)."""
        out: list[str] = []
        for name in v:
            if name.startswith("kind:"):
                kind = name.removeprefix("kind:")
                if kind not in get_args(entries.Kind):
                    raise ValueError(f"{name!r}: no such kind; valid: {', '.join(get_args(entries.Kind))}")
                out += entries.names(kind)  # type: ignore[arg-type]
            else:
                out.append(name)
        return out

    @field_validator("seeds")
    @classmethod
    def _seeds(cls, v: int | list[int]) -> int | list[int]:
        if isinstance(v, int) and v < 1:
            raise ValueError("a seed count must be at least 1")
        if isinstance(v, list) and (not v or any(s < 0 for s in v)):
            raise ValueError("a seed list must be non-empty and non-negative")
        return v

    @field_validator("bco")
    @classmethod
    def _bco(cls, v: dict[str, Any]) -> dict[str, Any]:
        return check_overrides(v)

    @field_validator("entry")
    @classmethod
    def _entry(cls, v: str) -> str:
        try:
            name = v.format(method="m", suffix="")
        except (KeyError, IndexError, ValueError) as e:
            raise ValueError(f"entry template {v!r}: only {{method}} and {{suffix}} ({e})") from None
        if not re.fullmatch(r"[A-Za-z0-9._-]+", name):
            raise ValueError(f"entry template {v!r} makes no safe file name")
        return v


class Suite(BaseModel):
    """A named list of groups, plus other suites it includes (by name or relative path)."""

    model_config = ConfigDict(extra="forbid")
    name: str
    description: str = ""
    include: list[str] = Field(default_factory=list)
    groups: list[Group] = Field(default_factory=list)


def check_overrides(overrides: dict[str, Any]) -> dict[str, Any]:
    """BCO overrides checked as ``--config``'s are (xdio_bench.evaluation.bco.check_overrides:
    known fields, each value of its type and range); lists stay lists (JSON form)."""
    from xdio_bench.evaluation.bco import check_overrides as check_bco

    return {k: list(v) if isinstance(v, tuple) else v for k, v in check_bco(overrides).items()}


def settings_dict(setting: Setting, overrides: dict[str, Any]) -> dict[str, Any]:
    """The ``config.settings`` of a results file (what ``eval`` writes), in JSON form."""
    return {
        "num_demos": setting.num_demos,
        "num_proxy": setting.num_proxy,
        "alpha_iterations": setting.alpha_iterations,
        "overrides": {k: list(v) if isinstance(v, tuple) else v for k, v in sorted(overrides.items())},
        **protocol_setting(setting.protocol),
    }


def settings_hash(settings: dict[str, Any]) -> str:
    """A short, stable hash of a settings dict (sorted-key JSON): part of a run's store key."""
    return sha256_json(settings)[:12]


def entry_suffix(settings: dict[str, Any]) -> str:
    """-k<K>, -m<M>, -alpha<N>: the file-name suffix ``sweep`` has always used; BCO overrides add
    -bco<hash>, so that an entry off the protocol's budgets never shares a file name with the
    method's own (``eval``'s ``results/<method>.json``); the named protocol adds -named."""
    pairs = (
        ("k", settings.get("num_demos")),
        ("m", settings.get("num_proxy")),
        ("alpha", settings.get("alpha_iterations") or None),
    )
    suffix = "".join(f"-{k}{v}" for k, v in pairs if v is not None)
    if settings.get("overrides"):
        digest = sha256_json(settings["overrides"])[:8]
        suffix += f"-bco{digest}"
    return suffix + file_suffix(settings_protocol(settings))


def method_slug(spec: str) -> str:
    """A method spec as a file-name part (``pkg.mod:Cls`` -> ``pkg.mod.Cls``)."""
    slug = re.sub(r"[^A-Za-z0-9._-]", ".", spec)
    if slug != spec.replace(":", "."):  # odd characters: keep distinct specs distinct
        slug += "-" + sha256_bytes(spec.encode())[:8]
    return slug


@dataclass(frozen=True)
class Unit:
    """One run: method spec, task (short name), seed, settings; and the entry it belongs to."""

    method: str
    task: str
    seed: int
    settings_json: str  # canonical JSON of the settings dict (hashable)
    entry: str

    @property
    def settings(self) -> dict[str, Any]:
        return json.loads(self.settings_json)

    @property
    def settings_hash(self) -> str:
        return settings_hash(self.settings)

    @property
    def key(self) -> tuple[str, str, int, str]:
        return (self.method, self.task, self.seed, self.settings_hash)


def make_unit(method: str, task: str, seed: int, settings: dict[str, Any], entry: str | None = None) -> Unit:
    from xdio_bench.data.builder import trajectories_per_file
    from xdio_bench.tasks import get_task

    known = get_task(task)  # an unknown task: ValueError naming it
    k, most = (
        settings.get("num_demos"),
        min(trajectories_per_file(known.expert, known.domain_task(s)) for s in known.inference_splits),
    )
    if k is not None and k > most:
        raise ValueError(f"num_demos {k}: {known.key}'s files hold {most} demos a task")
    task = known.key
    template = entry or "{method}{suffix}"
    name = template.format(method=method_slug(method), suffix=entry_suffix(settings))
    return Unit(method, task, seed, json.dumps(settings, sort_keys=True), name)


def available_suites() -> dict[str, str]:
    """Suite name -> its description, for every suite shipped in the package."""
    out = {}
    for path in sorted(SUITES_DIR.glob("*.yaml")):
        try:
            out[path.stem] = load_suite(path).description
        except SuiteError as e:  # a broken shipped suite is a bug; list it rather than hide it
            out[path.stem] = f"(invalid: {e})"
    return out


def _suite_path(name: str, base: Path | None = None) -> Path:
    candidate = Path(name)
    if name.endswith((".yaml", ".yml")) or candidate.exists():
        path = candidate if candidate.is_absolute() or base is None else base / candidate
        if not path.exists() and candidate.exists():
            path = candidate
        if not path.is_file():
            raise SuiteError(f"suite file {name}: no such file")
        return path
    path = SUITES_DIR / f"{name}.yaml"
    if not path.exists():
        raise SuiteError(
            f"unknown suite {name!r}; valid: {', '.join(p.stem for p in sorted(SUITES_DIR.glob('*.yaml')))}"
            ", or a YAML file"
        )
    return path


def load_suite(name: str | Path, _seen: tuple[Path, ...] = ()) -> Suite:
    """A shipped suite by name, or a user's YAML file, validated; includes are merged in."""
    path = _suite_path(str(name)).resolve()
    if path in _seen:
        raise SuiteError(f"{path}: includes itself (through {' -> '.join(p.name for p in _seen)})")
    try:
        raw = yaml.safe_load(path.read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as e:
        raise SuiteError(f"{path}: not a readable YAML file ({yaml_problem(e)})") from None
    if not isinstance(raw, dict):
        raise SuiteError(f"{path}: a suite is a mapping with name, groups (and include); got {type(raw).__name__}")
    raw.setdefault("name", path.stem)
    try:
        suite = Suite.model_validate(raw)
    except ValidationError as e:
        problems = "; ".join(f"{'.'.join(str(p) for p in err['loc']) or 'suite'}: {err['msg']}" for err in e.errors())
        raise SuiteError(f"{path}: {problems}") from None
    from xdio_bench.tasks import get_task

    for i, group in enumerate(suite.groups):
        for t in [] if group.tasks == "all" else group.tasks:
            try:
                get_task(t)
            except ValueError as e:
                raise SuiteError(f"{path}: groups.{i}.tasks: {e}") from None
    groups = []
    for inc in suite.include:
        target = _suite_path(inc, path.parent) if inc.endswith((".yaml", ".yml")) else inc
        groups += load_suite(target, (*_seen, path)).groups
    return suite.model_copy(update={"groups": groups + suite.groups})


def _seeds(spec: int | list[int]) -> list[int]:
    return list(range(spec)) if isinstance(spec, int) else sorted(set(spec))


def in_protocol(suite: Suite, protocol: str) -> Suite:
    """``suite`` with every setting of every group in ``protocol`` (``--protocol named``)."""
    return suite.model_copy(
        update={
            "groups": [
                g.model_copy(update={"settings": [st.model_copy(update={"protocol": protocol}) for st in g.settings]})
                for g in suite.groups
            ]
        }
    )


def expand(
    suite: Suite,
    methods: list[str] | None = None,
    tasks: list[str] | None = None,
    seeds: list[int] | None = None,
    overrides: dict[str, Any] | None = None,
) -> list[Unit]:
    """The suite's runs, in order and without duplicates. ``methods`` replaces every new-methods
    group's methods (reference groups are left out); ``tasks`` keeps only those tasks; ``seeds``
    replaces every group's seeds; ``overrides`` (BCO) are laid over every group's."""
    from xdio_bench.tasks import board_tasks, get_task

    keep = {get_task(t).key for t in tasks} if tasks else None
    units: dict[tuple, Unit] = {}
    for group in suite.groups:
        if methods and not group.new_methods:
            continue
        names = [t.key for t in board_tasks()] if group.tasks == "all" else [get_task(t).key for t in group.tasks]
        bco = {**group.bco, **check_overrides(overrides or {})}
        for method in methods or group.methods:
            for setting in group.settings:
                settings = settings_dict(setting, bco)
                for task in names:
                    if keep is not None and task not in keep:
                        continue
                    for seed in seeds if seeds is not None else _seeds(group.seeds):
                        unit = make_unit(method, task, seed, settings, group.entry)
                        units.setdefault(unit.key, unit)
    return list(units.values())


def grid(
    methods: list[str], tasks: list[str], seeds: list[int], setting: Setting, overrides: dict[str, Any] | None = None
) -> list[Unit]:
    """An ad-hoc grid (``sweep --method … --task …`` without ``--suite``) as units."""
    try:
        group = Group(methods=methods, tasks=tasks, seeds=seeds, settings=[setting], bco=overrides or {})
    except ValidationError as e:
        raise SuiteError("; ".join(err["msg"] for err in e.errors())) from None
    return expand(Suite(name="sweep", groups=[group]))


@dataclass(frozen=True)
class Plan:
    """What a sweep runs (``units``) and which units name the results files it then builds
    (``entries``: every unit of the entries it touches, whatever ``--task``/``--seeds`` chose;
    ``any_task``: an ad-hoc grid's files gather the method's runs on every task)."""

    units: list[Unit]
    entries: list[Unit]
    any_task: bool


def plan(
    suite: str | Path | None,
    methods: list[str] | None,
    tasks: list[str] | None,
    seeds: list[int] | None,
    setting: Setting,
    overrides: dict[str, Any],
) -> Plan:
    """A sweep's plan: a suite (narrowed by ``tasks`` / ``seeds``, its methods replaced by
    ``methods``), or the ad-hoc grid methods × tasks × seeds at ``setting``."""
    if suite is None:
        if not methods or not tasks or not seeds:
            raise SuiteError("an ad-hoc sweep needs methods, tasks and seeds")
        units = grid(methods, tasks, seeds, setting, overrides)
        return Plan(units, units, any_task=True)
    if setting.model_copy(update={"protocol": Setting().protocol}) != Setting():
        raise SuiteError("K, M and alpha come from the suite; write a suite file to vary them")
    chosen = load_suite(suite)
    if setting.protocol != Setting().protocol:  # --protocol named: the suite's grid in the named track
        chosen = in_protocol(chosen, setting.protocol)
    units = expand(chosen, methods=methods, tasks=tasks, seeds=seeds, overrides=overrides)
    touched = {u.entry for u in units}
    entries = [u for u in expand(chosen, methods=methods, overrides=overrides) if u.entry in touched]
    return Plan(units, entries, any_task=False)
