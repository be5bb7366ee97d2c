"""The two protocols a method can be run in (docs/specification.md §5), and the relabelling that
turns a named problem into an anonymous one and the method's map back.

* ``anonymous`` (the ranked protocol, the paper's setting): each domain's body dimensions are
  handed in an order drawn from the run seed's own stream (``SALT_ANONYMOUS_ORDER``; the expert's
  permutation first, then the agent's, independently), under neutral labels ``body-0`` … and
  ``goal-0``, ``goal-1``; the inference splits are ``inference-0`` …; there is no task id and no
  invariant-dimension hint. Kept: the family, the dimensions, the splits' data, which columns
  are body and which goal (the goal is in the shared world frame and passes through unmapped).
* ``named``: the problem as built (names, documented order, task id): a track of its own.

The method's map acts on anonymous columns; :meth:`Relabelling.restore` composes it with the
two permutations, so BCO, the map checks and the results file see the documented layout.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from xdio_bench.envs.base import StateStructure
from xdio_bench.methods import AlignmentProblem, StateMap
from xdio_bench.seeding import SALT_ANONYMOUS_ORDER, stream

PROTOCOLS = ("anonymous", "named")
DEFAULT_PROTOCOL = "anonymous"
# 1: the named problem was the only one (every run before the field); 2: runs record their
# protocol, and the anonymous one is the default and the ranked one.
PROTOCOL_VERSION = 2


def settings_protocol(settings: dict | None) -> str:
    """The protocol of a results file's or unit's ``settings``: files written before the field
    existed ran the named problem (the only one there was)."""
    return check_protocol((settings or {}).get("protocol", "named"))


def protocol_setting(protocol: str) -> dict[str, str]:
    """A ``config.settings``' protocol part: ``{"protocol": "anonymous"}``, or nothing for the
    named protocol (every file before the field is a named one, so named settings stay the
    settings they always were and resume and collect into the shipped named entries)."""
    return {} if check_protocol(protocol) == "named" else {"protocol": protocol}


def file_suffix(protocol: str) -> str:
    """What a results file's or entry's name adds for ``protocol``: ``-named`` for the named one."""
    return "-named" if check_protocol(protocol) == "named" else ""


def check_protocol(protocol: str) -> str:
    if protocol not in PROTOCOLS:
        raise ValueError(f"--protocol must be one of {', '.join(PROTOCOLS)}, got {protocol!r}")
    return protocol


@dataclass(frozen=True)
class Relabelling:
    """The body orders of one anonymous problem: anonymous column j of a domain is its
    documented column ``order[j]``."""

    expert_order: np.ndarray
    agent_order: np.ndarray

    def restore(self, state_map: StateMap) -> StateMap:
        """The map in documented coordinates: documented expert body -> documented agent body."""
        expert_order, agent_back = self.expert_order, np.argsort(self.agent_order)

        def documented(body_states: np.ndarray) -> np.ndarray:
            mapped = state_map(np.ascontiguousarray(np.asarray(body_states)[:, expert_order]))
            mapped = np.asarray(mapped)
            if mapped.ndim != 2 or mapped.shape[1] != len(agent_back):
                return mapped  # the protocol's shape check names the culprit
            return mapped[:, agent_back]

        return documented


def _neutral(structure: StateStructure) -> StateStructure:
    names = tuple(f"body-{i}" for i in range(structure.body_dim)) + tuple(f"goal-{i}" for i in range(structure.n_goal))
    return StateStructure(names, n_goal=structure.n_goal)


def _relabel(trajectories: list[np.ndarray], structure: StateStructure, order: np.ndarray) -> list[np.ndarray]:
    return [
        np.ascontiguousarray(np.concatenate([t[:, structure.body][:, order], t[:, structure.goal]], axis=1))
        for t in trajectories
    ]


def anonymise(problem: AlignmentProblem, seed: int) -> tuple[AlignmentProblem, Relabelling]:
    """The anonymous problem of a named one for run ``seed``, and how to map back."""
    rng = stream(seed, SALT_ANONYMOUS_ORDER)
    e, a = problem.expert_structure, problem.agent_structure
    relabelling = Relabelling(rng.permutation(e.body_dim), rng.permutation(a.body_dim))
    inference = {
        f"inference-{i}": _relabel(demos, e, relabelling.expert_order)
        for i, demos in enumerate(problem.expert_inference.values())
    }
    anonymous = replace(
        problem,
        task=None,
        protocol="anonymous",
        expert_structure=_neutral(e),
        agent_structure=_neutral(a),
        expert_proxy={s: _relabel(ts, e, relabelling.expert_order) for s, ts in problem.expert_proxy.items()},
        agent_proxy={s: _relabel(ts, a, relabelling.agent_order) for s, ts in problem.agent_proxy.items()},
        expert_inference=inference,
    )
    return anonymous, relabelling


def handed_problem(
    problem: AlignmentProblem, protocol: str, seed: int, privileged: bool
) -> tuple[AlignmentProblem, Relabelling | None]:
    """What a method is handed in ``protocol``: privileged entries (the ceilings, the oracle)
    read the task's physics or hidden data by definition, so they always get the named one."""
    if check_protocol(protocol) == "named" or privileged:
        return problem, None
    return anonymise(problem, seed)


def describe(problem: AlignmentProblem, relabelling: Relabelling | None = None) -> list[str]:
    """What a method is handed, as lines of text (``xdio-bench problem``): every field of the
    problem, the data's shapes and one state, and, for an anonymous problem, the orders the
    benchmark keeps from the method."""

    def layout(structure: StateStructure) -> str:
        body, goal = structure.names[structure.body], structure.names[structure.goal]
        if body == _neutral(structure).names[structure.body] and len(body) > 2:
            body = (body[0], "…", body[-1])
        invariant = f"; invariant {[structure.names[i] for i in structure.invariant]}" if structure.invariant else ""
        return f"{structure.dim} columns: body {' '.join(body)} | goal {' '.join(goal)}{invariant}"

    def splits(data: dict[str, list[np.ndarray]]) -> str:
        def one(name: str, ts: list[np.ndarray]) -> str:
            lengths = sorted({len(t) for t in ts})
            steps = str(lengths[0]) if len(lengths) == 1 else f"{lengths[0]}-{lengths[-1]}"
            return f"{name} {len(ts)}×({steps}, {ts[0].shape[1]}) {ts[0].dtype}"

        return ", ".join(one(name, ts) for name, ts in data.items())

    first = next(iter(problem.expert_proxy.values()))[0][0]
    lines = [
        f"protocol          {problem.protocol} (protocol version {PROTOCOL_VERSION})",
        f"task              {problem.task}",
        f"family            {problem.family}",
        f"num_proxy         {problem.num_proxy}",
        f"num_demos         {problem.num_demos}",
        f"expert_structure  {layout(problem.expert_structure)}",
        f"agent_structure   {layout(problem.agent_structure)}",
        f"expert_proxy      {splits(problem.expert_proxy)}",
        f"agent_proxy       {splits(problem.agent_proxy)}",
        f"expert_inference  {splits(problem.expert_inference)}",
        f"first expert state of {problem.proxy_splits[0]}: "
        f"{np.array2string(first, precision=3, max_line_width=10_000)}",
    ]
    if relabelling is not None:
        lines.append(
            "kept from the method: anonymous body column j is documented column order[j]; "
            f"expert order {relabelling.expert_order.tolist()}, agent order {relabelling.agent_order.tolist()}"
        )
    return lines
