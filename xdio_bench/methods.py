"""The method interface (docs/specification.md §5): what a correspondence method gets, and what it must return.

A method is any object with a ``name`` and a ``fit(problem, *, seed)`` that returns a state map;
nothing needs to inherit from this package's classes::

    class MyMethod:
        name = "mine"
        def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
            return lambda body_states: body_states[:, :problem.agent_structure.body_dim]

Methods are named on the command line as a reference entry (``identity``, ``moment-matching``,
``random``, ``self-demo``, the paper's entries ``xdio``, ``cca``, ``if``, ``cyclegan``, and the later
``gw`` and ``tcc``), as ``package.module:Class``, or by the name of an entry point in the group
``xdio_bench.methods``.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import re
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from xdio_bench.entries import ENTRIES
from xdio_bench.envs.base import StateStructure

ENTRY_POINT_GROUP = "xdio_bench.methods"


@runtime_checkable
class StateMap(Protocol):
    """ψ: maps an (n, body_E) float array of expert body states to an (n, body_A) array."""

    def __call__(self, body_states: np.ndarray, /) -> np.ndarray: ...


@runtime_checkable
class CorrespondenceMethod(Protocol):
    name: str

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap: ...


@dataclass(frozen=True)
class AlignmentProblem:
    """Everything a method may see (docs/specification.md §5), and nothing else.

    Trajectories are full states (body dims then goal dims), float32, one array per trajectory;
    expert and agent trajectories are unpaired and unaligned. There are no actions, no agent
    inference data (that is the hidden oracle) and no environment handle.

    In the ``anonymous`` protocol (the ranked one) each domain's body dimensions come in a
    seeded random order under neutral labels (``body-0`` …), the inference splits are named
    ``inference-0`` …, and ``task`` is None: a method learns which input is which or not at
    all. The ``named`` protocol hands the documented names, order and task id.
    """

    task: str | None  # e.g. "xDIO/V-R2R-v0"; None when anonymous
    expert_structure: StateStructure
    agent_structure: StateStructure
    expert_proxy: dict[str, list[np.ndarray]]  # proxy split -> expert trajectories
    agent_proxy: dict[str, list[np.ndarray]]  # proxy split -> agent trajectories
    expert_inference: dict[str, list[np.ndarray]]  # inference split -> expert demos
    num_proxy: int
    num_demos: int
    family: str  # the agent domain's family ("reacher", "locomotion")
    protocol: str = "named"  # "anonymous" or "named" (what the fields above hold)

    @property
    def proxy_splits(self) -> tuple[str, ...]:
        return tuple(self.expert_proxy)

    def expert_body(self, trajectories: list[np.ndarray]) -> list[np.ndarray]:
        return [t[:, self.expert_structure.body] for t in trajectories]

    def agent_body(self, trajectories: list[np.ndarray]) -> list[np.ndarray]:
        return [t[:, self.agent_structure.body] for t in trajectories]


class MethodError(ValueError):
    """A method name that cannot be resolved, or a method that cannot run on a task."""


def reads_hidden_data(method: object) -> bool:
    """An oracle (``oracle``: handed the agent's hidden demos) or a privileged ceiling
    (``privileged``: reads both domains' physics or hidden data): never ranked, and always
    handed the named problem."""
    return bool(getattr(method, "oracle", False) or getattr(method, "privileged", False))


def require_names(problem: AlignmentProblem, name: str) -> str:
    """``problem.task`` for a learning-free map that reads state names and the task's documented
    meaning; MethodError (the run is not-applicable) in the anonymous protocol, which has none."""
    if problem.protocol != "named" or problem.task is None:
        raise MethodError(f"{name} reads state names and the task id: it runs in the named protocol only")
    return problem.task


# The reference entries' classes, by name (xdio_bench/entries.py: their kinds and tracks).
REFERENCE_METHODS: dict[str, str] = {e.name: e.target for e in ENTRIES}


def _load_object(spec: str) -> object:
    module_name, _, attr = spec.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as e:
        raise MethodError(f"method {spec!r}: cannot import module {module_name!r} ({e})") from None
    try:
        return getattr(module, attr)
    except AttributeError:
        raise MethodError(f"method {spec!r}: module {module_name!r} has no {attr!r}") from None


def resolve_method(name: str) -> CorrespondenceMethod:
    """A method instance from a reference name, ``package.module:Class`` or an entry point."""
    if name in REFERENCE_METHODS:
        target = _load_object(REFERENCE_METHODS[name])
    elif ":" in name:
        target = _load_object(name)
    else:
        points = {ep.name: ep for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)}
        if name not in points:
            valid = sorted(REFERENCE_METHODS) + sorted(points)
            raise MethodError(f"unknown method {name!r}; valid: {', '.join(valid)}, or package.module:Class")
        target = points[name].load()
    method = target() if isinstance(target, type) else target
    if not isinstance(method, CorrespondenceMethod):
        raise MethodError(f"method {name!r} has no `name` and `fit(problem, *, seed)`")
    check_method_name(method.name, name)
    return method


# A method's ``name`` names its results (``results/<name>.json``), its runs in a results file and
# on the board: a slug. The one slug rule: the leaderboard's entry names use it too.
METHOD_NAME_PATTERN = r"[a-z0-9][a-z0-9._-]{0,63}"


def check_method_name(name: object, spec: str) -> str:
    """``name`` if it is a slug (lower-case letters, digits, '.', '_', '-'; at most 64, no '..'),
    else a MethodError naming ``spec``: an empty or odd name would be written as it is."""
    if not isinstance(name, str) or not re.fullmatch(METHOD_NAME_PATTERN, name) or ".." in name:
        raise MethodError(
            f"method {spec!r}: its name {name!r} is not a slug (lower-case letters, digits, "
            "'.', '_', '-', starting with a letter or digit; at most 64, no '..')"
        )
    return name
