"""What every xDIO body shares: a declared state layout, self-contained episode limits and a
reward decomposed into named terms.

The split follows dm_control's suite: a body (this module and its subclasses) knows what it can
measure; the task (goals, success, reward) is configured through constructor arguments, so that
one env class serves every task of its family.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
from gymnasium.envs.mujoco.mujoco_env import MujocoEnv

ASSETS = Path(__file__).parent / "assets"


def closed_fraction(start: float, end: float, radius: float) -> float:
    """The fraction of the way from ``start`` to within ``radius`` of a goal closed at distance
    ``end``, clipped to [0, 1]: the graded measure of a reach (an arm's or a body's)."""
    if end < radius or start <= radius:
        return 1.0
    return float(min(max((start - end) / (start - radius), 0.0), 1.0))


def _warn(message: str) -> None:
    warnings.warn(f"MuJoCo: {message}", RuntimeWarning, stacklevel=2)


def route_mujoco_warnings() -> None:
    """Send MuJoCo's warnings to Python's ``warnings`` (where tests and users can see and filter
    them) instead of the ``MUJOCO_LOG.TXT`` it otherwise appends to in the working directory.
    Leaves a handler someone else installed alone."""
    if mujoco.get_mju_user_warning() is None:
        mujoco.set_mju_user_warning(_warn)


route_mujoco_warnings()


@dataclass(frozen=True)
class StateStructure:
    """Layout of a domain's state vector: body dimensions first, then the 2 goal dimensions.

    A state map acts on ``state[body]`` only; ``state[goal]`` is in a world frame shared by both
    domains of a cross-domain task and passes through unchanged.
    """

    names: tuple[str, ...]
    n_goal: int = 2
    # Body dims whose absolute value the dynamics do not depend on (an unlimited base joint's
    # angle, a torso's position on the ground). The protocol's inverse dynamics model sees their
    # change over a step but not their value, so it generalises from random exploration near the
    # start to demonstrations that travel far from it.
    invariant: tuple[int, ...] = ()

    @property
    def dim(self) -> int:
        return len(self.names)

    @property
    def body(self) -> slice:
        return slice(0, self.dim - self.n_goal)

    @property
    def goal(self) -> slice:
        return slice(self.dim - self.n_goal, self.dim)

    @property
    def body_dim(self) -> int:
        return self.dim - self.n_goal

    def to_dict(self) -> dict[str, Any]:
        return {
            "dim": self.dim,
            "body": [self.body.start, self.body.stop],
            "goal": [self.goal.start, self.goal.stop],
            "names": list(self.names),
            "invariant": list(self.invariant),
        }


def compile_variant(xml_path: Path, edit: Callable[[Any], None]) -> mujoco.MjModel:
    """Compile a model variant: load ``xml_path`` with ``dm_control.mjcf``, apply ``edit`` to the
    MJCF root element, and compile the result.

    Variants (a changed damping, added legs) are expressed as edits of the shipped base model so
    that what differs between two domains is written down in one place.
    """
    from dm_control import mjcf  # imported here: only variants need it (MUJOCO_GL: see __init__)

    root = mjcf.from_path(str(xml_path))
    edit(root)
    return mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())


class XDIOMujocoEnv(MujocoEnv):
    """MujocoEnv with the conventions every xDIO env follows.

    * ``state_structure`` declares which slice of the observation is body and which is goal.
    * Every reward term is returned in ``info`` under a key starting with ``reward_``; the terms
      sum to the reward exactly.
    * The env truncates itself after ``max_episode_steps`` steps, because within one registered
      cross-domain id the limit depends on the task (reaching: 100, writing: 300) and a
      registration-level ``TimeLimit`` cannot express that.
    """

    state_structure: StateStructure

    def __init__(
        self,
        xml_file: str | Path,
        frame_skip: int,
        max_episode_steps: int,
        model_edit: Callable[[Any], None] | None = None,
        **mujoco_kwargs: Any,
    ) -> None:
        self._model_edit = model_edit
        self.max_episode_steps = int(max_episode_steps)
        self._elapsed_steps = 0
        path = Path(xml_file)
        if not path.is_absolute():
            path = ASSETS / path
        MujocoEnv.__init__(self, str(path), frame_skip, observation_space=None, **mujoco_kwargs)

    def _initialize_simulation(self) -> tuple[mujoco.MjModel, mujoco.MjData]:
        if self._model_edit is None:
            model = mujoco.MjModel.from_xml_path(self.fullpath)
        else:
            model = compile_variant(Path(self.fullpath), self._model_edit)
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, self.width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, self.height)
        return model, mujoco.MjData(model)

    def _tick(self) -> bool:
        """Count one step; return whether the episode is truncated by the time limit."""
        self._elapsed_steps += 1
        return self._elapsed_steps >= self.max_episode_steps

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self._elapsed_steps = 0
        return super().reset(seed=seed, options=options)
