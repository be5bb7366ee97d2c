"""The benchmark in one table: domains, their tasks, and the cross-domain tasks (docs/specification.md §2–§3;
the camera-viewpoint tasks VC-R2R and VC-R2W: docs/camera_viewpoint.md).

A *domain* is a body (an env class plus constructor arguments). A *domain task* is one goal set
of that body (``wall-E``, ``corner-NE``, ``write-C``, ``arc-45``), given as more constructor
arguments. A *cross-domain task* pairs an expert domain with an agent domain and names which
domain tasks are its proxy and inference splits.

Every id is registered with Gymnasium in :func:`register_envs`, called on ``import xdio_bench``.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal

import gymnasium

from xdio_bench.families import FamilyName, get_family
from xdio_bench.sealing import check_unsealed

NAMESPACE = "xDIO"


DEMOS_PER_FILE = 200  # successful expert demonstrations a dataset file holds (docs/specification.md §4)


@dataclass(frozen=True)
class ExpertSpec:
    """Who demonstrates a domain (docs/specification.md §4): the analytic controller, or PPO
    weights (``xdio_bench/experts/weights/<policy>.safetensors``) observing ``features``, behind
    a safety filter if it has one; and how many demos a dataset file of each task holds."""

    kind: Literal["analytic", "ppo"] = "analytic"
    policy: str | None = None  # the weights' name (ppo)
    features: Literal["ant", "cheetah"] | None = None  # what the policy observes (experts.locomotion.FEATURES)
    # SafetyFilter fields (experts.locomotion): the policy acts behind it on every task ...
    safety_filter: Mapping[str, Any] | None = None
    # ... or, on the tasks with a waypoint only, behind this one
    route_safety_filter: Mapping[str, Any] | None = None
    route_policy: str | None = None  # the weights that act on tasks with a waypoint, if not ``policy``
    demos: Mapping[str, int] = field(default_factory=dict)  # demos a file holds, where not DEMOS_PER_FILE

    def __post_init__(self) -> None:
        if (self.kind == "ppo") != (self.policy is not None and self.features is not None):
            raise ValueError(f"an expert of kind {self.kind!r} has weights and features exactly when it is ppo")

    def demos_per_file(self, task: str) -> int:
        return self.demos.get(task, DEMOS_PER_FILE)


ANALYTIC = ExpertSpec()


@dataclass(frozen=True)
class Domain:
    """A body: which env class builds it, with which arguments, the tasks it can be set, and its
    expert."""

    name: str
    family: FamilyName
    entry_point: str
    kwargs: Mapping[str, Any]
    tasks: Mapping[str, Mapping[str, Any]]
    description: str
    version: int = 0
    expert: ExpertSpec = ANALYTIC

    def __post_init__(self) -> None:
        # the family's fixed exploration task (docs/protocol.md) must be one of the body's
        explore = get_family(self.family).exploration_task
        if explore not in self.tasks:
            raise ValueError(f"domain {self.name}: no task {explore!r}, its family's exploration task")

    @property
    def env_id(self) -> str:
        return f"{NAMESPACE}/{self.name}-v{self.version}"

    def make(self, task: str | None = None, **overrides: Any) -> gymnasium.Env:
        """Build the unwrapped env of this domain on ``task`` (default: its first task)."""
        task = task if task is not None else next(iter(self.tasks))
        if task not in self.tasks:
            raise ValueError(f"unknown task {task!r} for domain {self.name}; valid: {', '.join(self.tasks)}")
        module, cls = self.entry_point.split(":")
        env_cls = getattr(importlib.import_module(module), cls)
        return env_cls(**{**self.kwargs, **self.tasks[task], **overrides})


@dataclass(frozen=True)
class CrossDomainTask:
    """An expert domain, an agent domain, and the domain tasks of each split."""

    name: str
    expert: str
    agent: str
    proxy: tuple[str, ...]
    inference: Mapping[str, str]  # split name -> domain task
    description: str
    version: int = 0
    # False for a level of a dial (DIALS) that is not a board task of its own: the board's
    # columns, `eval`'s and the suites' default task lists leave it out; naming it runs it.
    board: bool = True
    # Which ceiling (evaluation/ceilings.py; docs/headroom.md) bounds it: the exact kinematic map
    # (arms), a regression on hidden time-aligned pairs (the v0 legs), a lookup into hidden agent
    # demos (the v1 legs).
    ceiling: Literal["kinematic", "aligned-regression", "aligned-lookup"] = "kinematic"

    @property
    def env_id(self) -> str:
        return f"{NAMESPACE}/{self.name}-v{self.version}"

    @property
    def key(self) -> str:
        """The short name commands take: ``M-A2A`` for version 0, ``M-A2A-v1`` after it."""
        return self.name if self.version == 0 else f"{self.name}-v{self.version}"

    @property
    def splits(self) -> dict[str, str]:
        """Split name (``proxy-0``…, ``inference-0``… or ``write-C``) -> domain task."""
        return {**{f"proxy-{j}": t for j, t in enumerate(self.proxy)}, **self.inference}

    @property
    def inference_splits(self) -> tuple[str, ...]:
        return tuple(self.inference)

    def domain(self, role: str) -> Domain:
        if role not in ("expert", "agent"):
            raise ValueError(f"unknown domain {role!r} for {self.env_id}; valid: expert, agent")
        return DOMAINS[self.expert if role == "expert" else self.agent]

    def domain_task(self, split: str) -> str:
        splits = self.splits
        if split not in splits:
            raise ValueError(f"unknown task {split!r} for {self.env_id}; valid: {', '.join(splits)}")
        return splits[split]

    def make(self, domain: str = "agent", task: str | None = None, **overrides: Any) -> gymnasium.Env:
        split = task if task is not None else self.inference_splits[0]
        return self.domain(domain).make(self.domain_task(split), **overrides)


# --- the arms -------------------------------------------------------------------------------
WALL_GOALS = {"wall-E": (0.25, 0.0), "wall-N": (0.0, 0.25), "wall-W": (-0.25, 0.0), "wall-S": (0.0, -0.25)}
_C = 0.25 / math.sqrt(2)  # 0.1768: the corners at the proxy goals' radius
CORNER_GOALS = {"corner-NE": (_C, _C), "corner-NW": (-_C, _C), "corner-SW": (-_C, -_C), "corner-SE": (_C, -_C)}
# The letter C of the writer task (docs/specification.md §3), its vertices visited in order from
# the upper right end anticlockwise.
LETTER_C: tuple[tuple[float, float], ...] = (
    (0.045, 0.248),
    (-0.045, 0.248),
    (-0.09, 0.17),
    (-0.045, 0.092),
    (0.045, 0.092),
)

REACHER_TASKS: Mapping[str, Mapping[str, Any]] = MappingProxyType(
    {
        **{name: {"goals": (goal,)} for name, goal in {**WALL_GOALS, **CORNER_GOALS}.items()},
        "write-C": {
            "goals": LETTER_C,
            "reward_type": "trace",
            "goal_radius": 0.03,
            "max_episode_steps": 300,
        },
    }
)

_REACHER = "xdio_bench.envs.reacher:ReacherEnv"
_REACHER_CAMERA = "xdio_bench.envs.reacher_camera:ReacherCameraEnv"


# The viewpoint dial (docs/dials.md): level k of VC-R2R and VC-R2W sees the arm through the
# pinhole camera with these settings (ReacherCameraEnv's PinholeCamera fields; {} is its default,
# the VC tasks' own camera). Level 0 looks straight down (the image is a similarity transform of
# the arm's plane); beyond level 3 the camera comes lower and nearer, so the perspective grows
# (docs/dials.md tabulates each level's depth ratio).
CAMERA_LEVELS: tuple[Mapping[str, float], ...] = (
    MappingProxyType({"elevation_deg": 90.0, "roll_deg": 0.0}),
    MappingProxyType({"elevation_deg": 70.0, "roll_deg": 10.0}),
    MappingProxyType({"elevation_deg": 55.0, "roll_deg": 20.0}),
    MappingProxyType({}),
    MappingProxyType({"elevation_deg": 30.0, "distance": 0.40}),
    MappingProxyType({"elevation_deg": 22.0, "distance": 0.36}),
    MappingProxyType({"elevation_deg": 15.0, "distance": 0.33}),
)
VC_LEVEL = 3  # the level VC-R2R and VC-R2W are (Reacher2Camera: the same ids and data)


def _camera_level(level: int) -> str:
    """The domain that sees Reacher2 through the viewpoint dial's camera ``level``."""
    return "Reacher2Camera" if level == VC_LEVEL else f"Reacher2Camera-L{level}"


# --- the legged bodies ----------------------------------------------------------------------
# Each task starts the body on a 2-degree arc of the 5 m circle centred at its angle, facing the
# centre (the goal). HalfCheetah is planar: its track runs along the radius, so its tasks differ
# only in where the track lies in the world (see xdio_bench.envs.halfcheetah.HalfCheetahEnv).
PROXY_ARCS = ("arc-0", "arc-90", "arc-180", "arc-270")
INFERENCE_ARCS = ("arc-45", "arc-135", "arc-225", "arc-315")

LOCOMOTION_TASKS: Mapping[str, Mapping[str, Any]] = MappingProxyType(
    {name: {"arc_center_deg": float(name.split("-")[1])} for name in PROXY_ARCS + INFERENCE_ARCS}
)

# The v1 legged benchmarks' inference tasks (docs/headroom.md): from the inference arcs' starts,
# round a waypoint 2.5 m from the goal and 60 degrees round from the start's direction (passed
# within 1 m), then on to the goal. No proxy task is a symmetric image of them, so the agent's own
# proxy demos turned onto the arc (a learning-free replay) miss the waypoint.
DETOUR_VIA = (2.5, 60.0)
DETOURS = tuple(f"detour-{arc.split('-')[1]}" for arc in INFERENCE_ARCS)
DETOUR_TASKS: Mapping[str, Mapping[str, Any]] = MappingProxyType(
    {name: {"arc_center_deg": float(name.split("-")[1]), "via": DETOUR_VIA, "via_tolerance": 1.0} for name in DETOURS}
)
# ... and M-A2C-v1's: from the inference arcs' starts, through the goal to a waypoint 2.5 m past
# it (passed within 1 m), then back to the goal. The planar cheetah can do it only by running
# back, which no proxy arc shows it: its own proxy demos run forward and never return.
OVERSHOOT_VIA = (2.5, 180.0)
OVERSHOOTS = tuple(f"overshoot-{arc.split('-')[1]}" for arc in INFERENCE_ARCS)
OVERSHOOT_TASKS: Mapping[str, Mapping[str, Any]] = MappingProxyType(
    {
        name: {"arc_center_deg": float(name.split("-")[1]), "via": OVERSHOOT_VIA, "via_tolerance": 1.0}
        for name in OVERSHOOTS
    }
)
ANT_TASKS: Mapping[str, Mapping[str, Any]] = MappingProxyType({**LOCOMOTION_TASKS, **DETOUR_TASKS, **OVERSHOOT_TASKS})
CHEETAH_TASKS: Mapping[str, Mapping[str, Any]] = MappingProxyType({**LOCOMOTION_TASKS, **OVERSHOOT_TASKS})

# M-A2A-v1's detour files (both ants) hold twice the demos: BCO on Ant4's own detour demos
# reaches the self-demo bar with 400, not with 200 (docs/headroom.md)
DETOUR_DEMOS: Mapping[str, int] = MappingProxyType({task: 2 * DEMOS_PER_FILE for task in DETOURS})

_ANT = "xdio_bench.envs.ant:AntEnv"
_CHEETAH = "xdio_bench.envs.halfcheetah:HalfCheetahEnv"

# A table: one row a domain, kept as rows (not as the formatter would lay it out)
# fmt: off
DOMAINS: dict[str, Domain] = {
    d.name: d
    for d in (
        Domain("Reacher2", "reacher", _REACHER, {"xml_file": "reacher2.xml"}, REACHER_TASKS,
               "planar 2-link arm, links 0.15 m + 0.15 m"),
        Domain("Reacher3", "reacher", _REACHER, {"xml_file": "reacher3.xml"}, REACHER_TASKS,
               "planar 3-link arm, links 0.1 m x 3"),
        Domain("Reacher2Friction", "reacher", _REACHER,
               {"xml_file": "reacher2.xml", "joint_damping": 2.0}, REACHER_TASKS,
               "Reacher2 with joint damping doubled (1 -> 2)"),
        Domain("Reacher2ThirdPerson", "reacher", _REACHER,
               {"xml_file": "reacher2.xml", "base_angle_offset": math.pi}, REACHER_TASKS,
               "Reacher2 seen from a 180-degree planar offset: theta1 reported as theta1 + pi"),
        Domain("Reacher2Camera", "reacher", _REACHER_CAMERA, {"xml_file": "reacher2.xml"}, REACHER_TASKS,
               "Reacher2 seen by a tilted, rolled pinhole camera: image-plane elbow and fingertip"),
        # The morphology dial's arms (docs/dials.md): equal links, Reacher2's 0.3 m reach.
        Domain("Reacher2Twin", "reacher", _REACHER, {"xml_file": "reacher2.xml"}, REACHER_TASKS,
               "Reacher2 itself under another name (its datasets are other episodes)"),
        *(Domain(f"Reacher{n}", "reacher", _REACHER, {"xml_file": f"reacher{n}.xml"}, REACHER_TASKS,
                 f"planar {n}-link arm, links {0.3 / n:g} m x {n}") for n in (4, 5, 6)),
        *(Domain(_camera_level(k), "reacher", _REACHER_CAMERA, {"xml_file": "reacher2.xml", "camera": dict(camera)},
                 REACHER_TASKS, f"Reacher2 through the viewpoint dial's camera {k}: Reacher2Camera's with "
                 + ", ".join(f"{field} {value:g}" for field, value in camera.items()))
          for k, camera in enumerate(CAMERA_LEVELS) if k != VC_LEVEL),
        # The legged experts: docs/experts_locomotion.md says why each filter and count is what it is.
        Domain("Ant4", "locomotion", _ANT, {"xml_file": "ant4.xml"}, ANT_TASKS,
               "gymnasium's 4-legged ant",
               expert=ExpertSpec("ppo", "Ant4", "ant", route_safety_filter=MappingProxyType({"horizon": 30}),
                                 demos=DETOUR_DEMOS)),
        Domain("Ant6", "locomotion", _ANT, {"xml_file": "ant4.xml", "n_legs": 6}, ANT_TASKS,
               "the ant with two more legs along +-x (same joint ranges, 12 actuators)",
               expert=ExpertSpec("ppo", "Ant6", "ant", safety_filter=MappingProxyType({}), demos=DETOUR_DEMOS)),
        Domain("HalfCheetah", "locomotion", _CHEETAH, {"xml_file": "halfcheetah.xml"},
               CHEETAH_TASKS, "gymnasium's planar half-cheetah on a track along the radius",
               expert=ExpertSpec("ppo", "HalfCheetah", "cheetah", route_policy="HalfCheetah-routes")),
    )
}
# fmt: on

_WALLS = tuple(WALL_GOALS)
_CORNERS = {f"inference-{j}": t for j, t in enumerate(CORNER_GOALS)}
_ARCS = {f"inference-{j}": t for j, t in enumerate(INFERENCE_ARCS)}
_DETOURS = {f"inference-{j}": t for j, t in enumerate(DETOURS)}
_OVERSHOOTS = {f"inference-{j}": t for j, t in enumerate(OVERSHOOTS)}

# A table: one row a task
# fmt: off
TASKS: dict[str, CrossDomainTask] = {
    t.key: t
    for t in (
        CrossDomainTask("D-R2R", "Reacher2Friction", "Reacher2", _WALLS, _CORNERS,
                        "dynamics: doubled joint friction -> nominal arm"),
        CrossDomainTask("V-R2R", "Reacher2ThirdPerson", "Reacher2", _WALLS, _CORNERS,
                        "viewpoint: third-person (theta1 + pi) -> first-person arm"),
        CrossDomainTask("V-R2W", "Reacher2ThirdPerson", "Reacher2", _WALLS, {"write-C": "write-C"},
                        "viewpoint, reach -> write the letter C"),
        CrossDomainTask("VC-R2R", "Reacher2Camera", "Reacher2", _WALLS, _CORNERS,
                        "viewpoint as a camera sees it: image-plane keypoints -> first-person arm"),
        CrossDomainTask("VC-R2W", "Reacher2Camera", "Reacher2", _WALLS, {"write-C": "write-C"},
                        "camera viewpoint, reach -> write the letter C"),
        CrossDomainTask("M-R2R", "Reacher3", "Reacher2", _WALLS, _CORNERS,
                        "morphology: 3-link arm -> 2-link arm"),
        CrossDomainTask("M-A2A", "Ant6", "Ant4", PROXY_ARCS, _ARCS,
                        "morphology: 6-legged ant -> 4-legged ant", ceiling="aligned-regression"),
        CrossDomainTask("M-A2C", "Ant4", "HalfCheetah", PROXY_ARCS, _ARCS,
                        "morphology: 4-legged ant -> planar half-cheetah", ceiling="aligned-regression"),
        # v1: the same bodies and proxy arcs, inference tasks no proxy task is a symmetric image
        # of; plain BCO (docs/headroom.md: why not BCOConfig.match_pace)
        CrossDomainTask("M-A2A", "Ant6", "Ant4", PROXY_ARCS, _DETOURS,
                        "morphology: 6-legged ant -> 4-legged ant, detours round a waypoint", version=1,
                        ceiling="aligned-lookup"),
        # v1: overshoot the goal and come back; plain BCO (the two experts take about as many
        # steps there: docs/headroom.md)
        CrossDomainTask("M-A2C", "Ant4", "HalfCheetah", PROXY_ARCS, _OVERSHOOTS,
                        "morphology: 4-legged ant -> planar half-cheetah, overshoot the goal and come back",
                        version=1, ceiling="aligned-lookup"),
        # The viewpoint dial's other levels (docs/dials.md): VC-R2R and VC-R2W through camera k.
        *(CrossDomainTask(f"{name}-L{k}", _camera_level(k), "Reacher2", _WALLS, inference,
                          f"the viewpoint dial, level {k}: {what}", board=False)
          for name, inference, what in (("VC-R2R", _CORNERS, "reach the corners"),
                                        ("VC-R2W", {"write-C": "write-C"}, "write the letter C"))
          for k in range(len(CAMERA_LEVELS)) if k != VC_LEVEL),
        # The morphology dial's other levels: an expert arm of n links (n = 3 is M-R2R).
        *(CrossDomainTask(f"M-R2R-N{n}", expert, "Reacher2", _WALLS, _CORNERS,
                          f"the morphology dial, level {n} links: {what}", board=False)
          for n, expert, what in ((2, "Reacher2Twin", "the agent's own arm (identity solves it)"),
                                  (4, "Reacher4", "4-link arm -> 2-link arm"),
                                  (5, "Reacher5", "5-link arm -> 2-link arm"),
                                  (6, "Reacher6", "6-link arm -> 2-link arm"))),
    )
}
# fmt: on

# The dials (docs/dials.md): each a tuple of task keys, easiest level first. A level that is a
# board task (VC-R2R, VC-R2W) is that task: same id, same data.
DIALS: dict[str, tuple[str, ...]] = {
    f"viewpoint-{what}": tuple(name if k == VC_LEVEL else f"{name}-L{k}" for k in range(len(CAMERA_LEVELS)))
    for what, name in (("reach", "VC-R2R"), ("letter", "VC-R2W"))
}
DIALS["morphology"] = ("M-R2R-N2", "M-R2R", "M-R2R-N4", "M-R2R-N5", "M-R2R-N6")


def dial_labels(dial: str) -> tuple[str, ...]:
    """The level names of ``dial`` (``L0`` …, ``N2`` …): a level that is a board task is named by
    its place (VC-R2R is L3, M-R2R is N3)."""
    keys = DIALS[dial]
    suffixes = [k.rsplit("-", 1)[1] for k in keys]
    own = [(i, x) for i, x in enumerate(suffixes) if x[:1] in "LN" and x[1:].isdigit()]
    letter, offset = own[0][1][0], int(own[0][1][1:]) - own[0][0]
    return tuple(f"{letter}{i + offset}" for i in range(len(keys)))


def board_tasks() -> list[CrossDomainTask]:
    """The tasks the board has a column for, in TASKS order (every task but the dials' own levels)."""
    return [t for t in TASKS.values() if t.board]


def get_task(name: str) -> CrossDomainTask:
    """Look a cross-domain task up by key (``V-R2R``, ``M-A2A-v1``) or id (``xDIO/V-R2R-v0``)."""
    check_unsealed(f"the task table ({name!r})", task_lookup=True)
    for task in TASKS.values():
        if name in (task.key, task.env_id, task.env_id.split("/")[1]):
            return task
    raise ValueError(f"unknown task {name!r}; valid: {', '.join(TASKS)}")


def expert_policies() -> list[str]:
    """The PPO policies the domains' ExpertSpecs name (their own and their route policies)."""
    return [p for d in DOMAINS.values() for p in (d.expert.policy, d.expert.route_policy) if p is not None]


def get_domain(name: str) -> Domain:
    if name not in DOMAINS:
        raise ValueError(f"unknown domain {name!r}; valid: {', '.join(DOMAINS)}")
    return DOMAINS[name]


def make_cross_domain_env(
    benchmark_task: str, domain: str = "agent", task: str | None = None, **overrides: Any
) -> gymnasium.Env:
    """Entry point of every ``xDIO/<task>-v0`` id."""
    return TASKS[benchmark_task].make(domain=domain, task=task, **overrides)


def make_domain_env(domain_name: str, task: str | None = None, **overrides: Any) -> gymnasium.Env:
    """Entry point of every ``xDIO/<domain>-v0`` id."""
    return DOMAINS[domain_name].make(task, **overrides)


def register_envs() -> None:
    """Register every cross-domain task id and every plain domain id (idempotent).

    Entry points are ``"module:function"`` strings, not callables, so that every spec serialises
    (``EnvSpec.to_json``, pickle): Minari stores the spec of the env a dataset was recorded in.
    """
    for t in TASKS.values():
        if t.env_id not in gymnasium.registry:
            gymnasium.register(
                t.env_id,
                entry_point=f"{__name__}:make_cross_domain_env",
                kwargs={"benchmark_task": t.key},
                disable_env_checker=False,
            )
    for d in DOMAINS.values():
        if d.env_id not in gymnasium.registry:
            gymnasium.register(d.env_id, entry_point=f"{__name__}:make_domain_env", kwargs={"domain_name": d.name})
