"""The shape of a leaderboard entry: its results file and its method card (pydantic v2 models).

Shape only: whether the numbers follow from one another is :mod:`xdio_bench.leaderboard.validate`'s
job. Every malformed input ends in one :class:`EntryError` line naming the file and the field
(``runs.3.inference.inference-0.returns.7: Input should be a finite number``).
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (
    AfterValidator,
    AllowInfNan,
    BaseModel,
    ConfigDict,
    Field,
    Strict,
    StrictBool,
    StrictInt,
    StrictStr,
    ValidationError,
    field_validator,
)

from xdio_bench.evaluation.results import FORMAT, ResultsError
from xdio_bench.methods import METHOD_NAME_PATTERN

# Entry files are read whole: anything larger is refused before parsing. The largest shipped
# entry (6 tasks x 10 seeds x 50 episodes) is about 0.6 MB.
MAX_ENTRY_BYTES = 8 * 1024 * 1024
MAX_CARD_BYTES = 64 * 1024
# Entry names become file names and URLs: a slug, never a path.
NAME_PATTERN = rf"^{METHOD_NAME_PATTERN}$"  # one slug rule for methods' and entries' names
SHA256 = r"^[0-9a-f]{64}$"


# A number, finite, never a string or a bool ("1.0" and true are refused, not coerced).
FiniteFloat = Annotated[float, Strict(), AllowInfNan(False)]


class EntryError(ResultsError):
    """An entry (results file or card) that cannot stand on the leaderboard; one line."""


def check_name(name: str, what: str = "entry name") -> str:
    """``name`` if it is a safe slug (letters, digits, ``.``, ``_``, ``-``; no ``..``)."""
    if not isinstance(name, str) or not re.match(NAME_PATTERN, name) or ".." in name:
        raise EntryError(
            f"{what} {name!r} is not a slug (lower-case letters, digits, '.', '_', '-'; at most 64, no '..' or '/')"
        )
    return name


class _Model(BaseModel):
    # An unknown key is refused, named (``runs.3.extra: Extra inputs are not permitted``): nothing
    # the benchmark did not write is copied onto the board.
    model_config = ConfigDict(extra="forbid", frozen=False)


class Split(_Model):
    returns: list[FiniteFloat] = Field(min_length=1)
    successes: list[StrictBool] = Field(min_length=1)
    mean_return: FiniteFloat
    success_rate: FiniteFloat = Field(ge=0.0, le=1.0)
    score: FiniteFloat
    # The graded measure per episode (recorded by every run written since it was added; absent in older runs).
    progress: list[Annotated[FiniteFloat, Field(ge=0.0, le=1.0)]] | None = None
    mean_progress: FiniteFloat | None = Field(default=None, ge=0.0, le=1.0)


class Host(_Model):
    """What decides a run's last bits besides the code: the CPU capability torch dispatches its
    kernels by, the CPU's vendor and model, the BLAS kernel family, and the numeric libraries'
    versions (xdio_bench.seeding.host)."""

    cpu_capability: StrictStr = Field(max_length=40)
    cpu_vendor: StrictStr | None = Field(default=None, max_length=40)  # these two recorded since 2026-12-22
    cpu_model: StrictStr | None = Field(default=None, max_length=120)
    blas: StrictStr | None = Field(default=None, max_length=80)
    machine: StrictStr = Field(max_length=40)
    torch: StrictStr = Field(max_length=40)
    numpy: StrictStr = Field(max_length=40)
    mujoco: StrictStr = Field(max_length=40)


# A method's `name` names files and shows on every page: a slug, as an entry name is.
MethodName = Annotated[str, Strict(), AfterValidator(lambda v: check_name(v, "method name"))]


class Run(_Model):
    method: MethodName
    task: StrictStr
    seed: StrictInt = Field(ge=0)
    status: Literal["ok", "failed", "not-applicable"]
    error: StrictStr | None = None
    inference: dict[str, Split] = {}
    score: FiniteFloat | None = None
    success_rate: FiniteFloat | None = Field(default=None, ge=0.0, le=1.0)
    progress: FiniteFloat | None = Field(default=None, ge=0.0, le=1.0)
    map_error: FiniteFloat | None = Field(default=None, ge=0.0)
    fit_seconds: FiniteFloat | None = Field(default=None, ge=0.0)
    total_seconds: FiniteFloat | None = Field(default=None, ge=0.0)
    dataset_hashes: dict[str, str] = {}
    hidden_data: StrictBool | None = None  # recorded by the benchmark since the leaderboard v2
    references_sha256: str | None = Field(default=None, pattern=SHA256)  # ditto
    # what the method was handed, and the protocol's version (absent before version 2: named)
    protocol: Literal["anonymous", "named"] | None = None
    protocol_version: StrictInt | None = Field(default=None, ge=2)
    # the host the run was made on (absent in runs made before runs recorded it)
    host: Host | None = None

    @field_validator("dataset_hashes")
    @classmethod
    def _hashes(cls, v: dict[str, str]) -> dict[str, str]:
        for key, digest in v.items():
            if not isinstance(digest, str) or not re.match(SHA256, digest):
                raise ValueError(f"{key}: not a sha256 hex digest")
        return v


class Settings(_Model):
    num_demos: StrictInt | None = Field(default=None, ge=1)
    num_proxy: StrictInt | None = Field(default=None, ge=1)
    alpha_iterations: StrictInt = Field(default=0, ge=0)
    overrides: dict[str, Any] = {}
    protocol: Literal["anonymous", "named"] | None = None  # absent before version 2: named


class Config(_Model):
    settings: Settings
    bco: dict[str, dict[str, Any]]


class Provenance(_Model):
    package_version: StrictStr
    git_commit: StrictStr | None
    references_sha256: str = Field(pattern=SHA256)
    python: StrictStr = Field(max_length=40)
    platform: StrictStr = Field(max_length=200)
    numpy: StrictStr = Field(max_length=40)
    torch: StrictStr = Field(max_length=40)
    mujoco: StrictStr = Field(max_length=40)
    gymnasium: StrictStr = Field(max_length=40)
    cpu_capability: StrictStr | None = Field(default=None, max_length=40)  # recorded since leaderboard v2


class RunProvenance(_Model):
    """Which runs ran under one provenance (``collect`` writes these, ``merge`` keeps them)."""

    provenance: Provenance
    runs: list[tuple[StrictStr, StrictInt]]


class MergedFrom(_Model):
    """A part ``merge`` read (the deprecated way of joining parallel evaluations)."""

    file: StrictStr = Field(max_length=1000)
    provenance: Provenance


class RunKey(_Model):
    task: StrictStr
    seed: StrictInt


class ResultsFile(_Model):
    format: Literal["xdio-bench-results-v1"]
    method: MethodName
    method_spec: StrictStr = Field(min_length=1, max_length=500)
    config: Config
    provenance: Provenance
    dataset_hashes: dict[str, str]
    runs: list[Run] = Field(min_length=1)
    summary: dict[str, dict[str, Any]] = {}  # its keys: validate.check_results (the recomputed ones)
    run_provenance: list[RunProvenance] = []
    created: StrictStr | None = Field(default=None, max_length=40)
    updated: StrictStr | None = Field(default=None, max_length=40)
    merged_from: list[MergedFrom] = []
    dropped_stale: list[RunKey] = []


class Card(_Model):
    """A method card: who made the method, where its code is, and what data it uses."""

    model_config = ConfigDict(extra="forbid")
    name: StrictStr
    method: MethodName = Field(description="the method's `name` in its results")
    version: StrictStr = Field(min_length=1, max_length=40)
    authors: list[StrictStr] = Field(min_length=1)
    code_url: StrictStr = Field(pattern=r"^(https?://\S+|repo:[\w./-]+)$")
    commit: StrictStr = Field(pattern=r"^[0-9a-f]{7,40}$")
    licence: StrictStr = Field(min_length=1, max_length=60)
    data: list[Literal["proxy-tasks", "expert-inference-states", "hidden-agent-demos", "privileged-physics"]] = Field(
        min_length=1
    )
    # the protocol the entry's runs were handed (docs/specification.md §5): checked against them
    protocol: Literal["anonymous", "named"]
    description: StrictStr = Field(default="", max_length=2000)

    @field_validator("name")
    @classmethod
    def _slug(cls, v: str) -> str:
        check_name(v, "card name")
        return v

    @property
    def track(self) -> str:
        """``adapted`` if the method reads the expert's inference-task states, else ``zero-shot``
        (``oracle`` where the card itself says it reads the hidden demos, or the domains' physics:
        a ceiling such as ``ground-truth``)."""
        if "hidden-agent-demos" in self.data or "privileged-physics" in self.data:
            return "oracle"
        return "adapted" if "expert-inference-states" in self.data else "zero-shot"


def one_line(path: Path, error: ValidationError) -> str:
    """A pydantic error as one line: the file, the first field's path, its message."""
    first = error.errors()[0]
    where = ".".join(str(p) for p in first["loc"]) or "(top level)"
    more = f" (and {error.error_count() - 1} more)" if error.error_count() > 1 else ""
    return f"{path}: {where}: {first['msg']}{more}"


def _read_limited(path: Path, limit: int) -> bytes:
    try:
        size = path.stat().st_size
    except OSError as e:
        raise EntryError(f"{path}: cannot be read ({e.strerror})") from None
    if not path.is_file():
        raise EntryError(f"{path}: not a file")
    if size > limit:
        raise EntryError(f"{path}: {size / 1e6:.1f} MB, more than the {limit / 1e6:.0f} MB an entry may have")
    return path.read_bytes()


def _no_constant(token: str) -> Any:
    raise ValueError(f"non-standard JSON token {token}")


def parse_results(path: Path) -> tuple[dict[str, Any], ResultsFile]:
    """Read a results file (size-limited, strict JSON) and check its shape.

    Returns the raw dict (what is copied onto the board) and the validated model."""
    payload = _read_limited(path, MAX_ENTRY_BYTES)
    try:
        raw = json.loads(payload.decode("utf-8"), parse_constant=_no_constant)
    except (UnicodeDecodeError, ValueError) as e:
        raise EntryError(f"{path}: not strict JSON ({str(e).splitlines()[0]})") from None
    if not isinstance(raw, dict):
        raise EntryError(f"{path}: not a JSON object")
    if raw.get("format") != FORMAT:
        raise EntryError(f"{path}: format: not an {FORMAT} file")
    try:
        model = ResultsFile.model_validate(raw)
    except ValidationError as e:
        raise EntryError(one_line(path, e)) from None
    return raw, model


def parse_card(path: Path) -> Card:
    """Read a method card (YAML, ``yaml.safe_load``) and check its shape."""
    payload = _read_limited(path, MAX_CARD_BYTES)
    try:
        raw = yaml.safe_load(payload.decode("utf-8"))
    except (UnicodeDecodeError, yaml.YAMLError) as e:
        raise EntryError(f"{path}: not readable YAML ({str(e).splitlines()[0]})") from None
    if not isinstance(raw, dict):
        raise EntryError(f"{path}: not a YAML mapping")
    try:
        return Card.model_validate(raw)
    except ValidationError as e:
        raise EntryError(one_line(path, e)) from None


class ProfileSplit(_Model):
    returns: list[FiniteFloat] = Field(min_length=1)
    successes: list[StrictBool] = Field(min_length=1)
    progress: list[Annotated[FiniteFloat, Field(ge=0.0, le=1.0)]] = Field(min_length=1)
    # written by the profiles of the first sessions; never shown: the board recomputes each score
    score: FiniteFloat | None = None


class Profile(_Model):
    """A tolerance profile (``xdio-bench diagnose``): per distortion, per split, the episodes."""

    task: StrictStr
    seed: StrictInt = Field(ge=0)
    splits: list[StrictStr] = Field(min_length=1)
    config: dict[str, Any]
    distortions: dict[str, dict[str, ProfileSplit]]
    # the agent's files its episodes come from; absent in profiles made before they recorded it
    dataset_hashes: dict[StrictStr, StrictStr] | None = None
    provenance: Provenance | None = None
