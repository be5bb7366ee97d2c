"""The evaluation protocol (docs/specification.md §6): one (method, task, seed) run from fit to normalised score."""

from __future__ import annotations

import contextlib
import functools
import signal
import threading
import time
import traceback
import warnings
from collections import OrderedDict
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from xdio_bench.data.store import load_references, reference_digest
from xdio_bench.evaluation import inverse_store
from xdio_bench.evaluation.anonymity import DEFAULT_PROTOCOL, PROTOCOL_VERSION, check_protocol, handed_problem
from xdio_bench.evaluation.bco import (
    MLP,
    BCOConfig,
    InverseModel,
    Policy,
    Transitions,
    bco,
    evaluate_policy,
    explore,
    fit_inverse_model,
    task_config,
)
from xdio_bench.evaluation.problem import HiddenData, build_problem
from xdio_bench.evaluation.scoring import normalised_score
from xdio_bench.families import FAMILIES
from xdio_bench.methods import AlignmentProblem, CorrespondenceMethod, MethodError, StateMap, reads_hidden_data
from xdio_bench.pace import pace_ratio, retime
from xdio_bench.rollout import Episode
from xdio_bench.sealing import SealedError, sealed
from xdio_bench.seeding import SALT_BEHAVIOURAL_CLONING, SALT_INVERSE_MODEL, host, seed_everything, stream
from xdio_bench.tasks import CrossDomainTask, get_task

FLOAT32_MAX = float(np.finfo(np.float32).max)


class MapError(ValueError):
    """A state map returned the wrong shape, values that are not real and finite, or raised."""


class MethodExit(Exception):
    """The method's own code (its fit, its map) raised a BaseException that is no Exception:
    SystemExit, a KeyboardInterrupt of its own making, GeneratorExit. Carried as an Exception,
    so that the run is recorded as failed with it, as with any other error of the method's."""

    def __init__(self, raised: BaseException) -> None:
        super().__init__(describe(raised))
        self.raised = raised


def describe(exc: BaseException) -> str:
    """``Type: message`` of ``exc`` (``Type`` alone where it has no message, e.g. KeyboardInterrupt())."""
    message = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {message}" if message else type(exc).__name__


@contextlib.contextmanager
def method_code() -> Iterator[None]:
    """Run a block of the method's own code so that nothing it raises ends the process.

    An Exception passes through (the caller records it). Any other BaseException becomes a
    :class:`MethodExit` (an Exception), with one exception: the user's own Ctrl-C. A
    KeyboardInterrupt does not say who raised it, so while the block runs a SIGINT handler notes
    that a real signal arrived (then hands it to the handler it replaced, which raises as
    before); after one, KeyboardInterrupt ends the evaluation whatever the method made of it —
    raised it, swallowed it and returned, or raised something else instead. An interrupted fit
    is not a result. Signals reach only the main thread: elsewhere no handler is needed, and a
    KeyboardInterrupt there is the method's own.
    """
    interrupted = False
    previous = signal.getsignal(signal.SIGINT) if threading.current_thread() is threading.main_thread() else None

    def on_sigint(signum: int, frame: Any) -> None:
        nonlocal interrupted
        interrupted = True
        if callable(previous):
            previous(signum, frame)
        elif previous != signal.SIG_IGN:  # SIG_DFL: end the evaluation as Python's default does
            signal.default_int_handler(signum, frame)

    # None: the handler was installed outside Python (cannot be restored); then every
    # KeyboardInterrupt in the main thread is taken for the user's, as it always was.
    watching = previous is not None
    if watching:
        signal.signal(signal.SIGINT, on_sigint)
    try:
        yield
    except Exception as e:
        if interrupted:
            raise KeyboardInterrupt from e
        raise
    except BaseException as e:
        is_main = threading.current_thread() is threading.main_thread()
        if interrupted or (isinstance(e, KeyboardInterrupt) and is_main and not watching):
            raise
        raise MethodExit(e) from e
    finally:
        if watching:
            signal.signal(signal.SIGINT, previous)
    if interrupted:
        raise KeyboardInterrupt


def apply_map(
    state_map: StateMap, problem: AlignmentProblem, trajectories: list[np.ndarray], method: str
) -> list[np.ndarray]:
    """Map the body dims of each expert trajectory; pass the goal dims through. Checks the map:
    its values must be real numbers (a complex map is refused, never cast to its real part),
    finite, and of the agent's shape."""
    e, a = problem.expert_structure, problem.agent_structure
    lengths = [len(t) for t in trajectories]
    states = np.concatenate(trajectories).astype(np.float64)
    try:
        with method_code():  # converting its output (np.asarray) may run the method's code too
            mapped = state_map(states[:, e.body].copy())
            mapped = mapped if isinstance(mapped, np.ndarray) else np.asarray(mapped)
    except Exception as exc:  # the user's code: report it, do not crash the sweep
        raised = exc.raised if isinstance(exc, MethodExit) else exc
        raise MapError(f"{method} on {problem.task}: the map raised {describe(raised)}") from exc
    if mapped.dtype.kind not in "iuf":
        raise MapError(
            f"{method} on {problem.task}: the map returned {mapped.dtype} values, expected real numbers (float or int)"
        )
    mapped = mapped.astype(np.float64, copy=False)
    if mapped.shape != (len(states), a.body_dim):
        raise MapError(
            f"{method} on {problem.task}: the map returned shape {mapped.shape}, expected {(len(states), a.body_dim)}"
        )
    if not np.all(np.isfinite(mapped)):
        raise MapError(f"{method} on {problem.task}: the map returned NaN or inf")
    if np.abs(mapped).max(initial=0.0) > FLOAT32_MAX:
        # finite in float64 but not in the float32 the states are stored as: the imitation step's
        # statistics overflow to NaN, so the run could not be scored
        raise MapError(
            f"{method} on {problem.task}: the map returned values beyond float32 range "
            f"(|x| up to {np.abs(mapped).max():.3g})"
        )
    full = np.concatenate([mapped, states[:, e.goal]], axis=1)
    return np.split(full, np.cumsum(lengths)[:-1])


def map_error(expert_env, agent_env, expert_states: np.ndarray, mapped_states: np.ndarray) -> float | None:
    """Mean ground-truth error of a map where the domains define one: the distance between the
    expert's and the mapped state's task-space position (the arms' fingertip, the ants' torso).
    ``expert_env`` / ``agent_env``: unwrapped envs of the two domains (any of their tasks)."""
    if not (hasattr(expert_env, "task_space_position") and hasattr(agent_env, "task_space_position")):
        return None
    e, a = expert_env.state_structure, agent_env.state_structure
    p_e = expert_env.task_space_position(expert_states[:, e.body])
    p_a = agent_env.task_space_position(mapped_states[:, a.body])
    return float(np.linalg.norm(p_e - p_a, axis=1).mean())


# Inverse models depend only on (agent domain, seed, config): one per process is enough. The
# most recent few only: a Ray worker runs many seeds, and a locomotion model holds ~100 MB of
# exploration data.
_INVERSE_CACHE: OrderedDict[tuple, InverseModel] = OrderedDict()
_INVERSE_CACHE_SIZE = 4
# Where inverse models are stored for other processes (None: not stored). ``sweep`` points it at
# its run store (``use_inverse_store``); see xdio_bench.evaluation.inverse_store.
_INVERSE_STORE: Path | None = None
# The domain task the agent explores in for its inverse model, per family: fixed, so that the
# model does not depend on which task of that agent domain a process happened to run first
# (V-R2W's write-C, 300 steps, explores differently from corner-NE, 100 steps). These are the
# tasks every shipped entry's sweep explored in (D-R2R and M-A2A / M-A2C's first inference task).
EXPLORATION_TASK = {name: family.exploration_task for name, family in FAMILIES.items()}


def use_inverse_store(root: str | Path | None) -> None:
    """Store inverse models under ``root`` and load them from there (None: neither)."""
    global _INVERSE_STORE
    _INVERSE_STORE = Path(root) if root is not None else None


def inverse_model_for(task: CrossDomainTask, seed: int, config: BCOConfig) -> InverseModel:
    key = (
        task.agent,
        seed,
        config.exploration_steps,
        config.inverse_hidden,
        config.inverse_steps,
        config.learning_rate,
        config.batch_size,
    )
    if key in _INVERSE_CACHE:
        _INVERSE_CACHE.move_to_end(key)
        return _INVERSE_CACHE[key]
    agent = task.domain("agent")
    explore_in = EXPLORATION_TASK.get(agent.family)
    explore_in = explore_in if explore_in in agent.tasks else next(iter(agent.tasks))
    env = agent.make(explore_in)
    body = env.unwrapped.state_structure.body

    def exploration() -> Transitions:
        return Transitions.from_episodes(explore(env, config.exploration_steps, seed), body)

    stored_key = path = None
    model = None
    if _INVERSE_STORE is not None:
        stored_key = inverse_store.inverse_key(task.agent, explore_in, seed, config)
        path = inverse_store.inverse_path(_INVERSE_STORE, stored_key)
        if path.exists():
            try:
                model = stored_inverse_model(path, stored_key, env, config, exploration)
            except inverse_store.InverseStoreError as e:
                warnings.warn(f"{e}; fitting it again", inverse_store.InverseStoreWarning, stacklevel=2)
    if model is None:
        rng = stream(seed, SALT_INVERSE_MODEL)
        model = fit_inverse_model(exploration(), env, config, rng)
        if path is not None:
            try:
                inverse_store.save_inverse(
                    path, stored_key, model.model.state_dict(), {"transitions": len(model.data.actions)}
                )
            except OSError as e:  # a cache: an unwritable store costs later runs a fit, not this run
                warnings.warn(
                    f"{path}: inverse model not stored ({e})", inverse_store.InverseStoreWarning, stacklevel=2
                )
    _INVERSE_CACHE[key] = model
    while len(_INVERSE_CACHE) > _INVERSE_CACHE_SIZE:
        _INVERSE_CACHE.popitem(last=False)
    return model


def stored_inverse_model(
    path: Path, stored_key: dict[str, Any], env: Any, config: BCOConfig, exploration: Callable[[], Transitions]
) -> InverseModel:
    """An inverse model read from the store (its weights bit for bit as fitted; its data
    re-explored only if BCO(α) asks for them). InverseStoreError if it does not fit ``env``."""
    structure = env.unwrapped.state_structure
    invariant = tuple(structure.invariant)
    n_in = 2 * structure.body_dim - len(set(invariant))
    n_out = env.action_space.shape[0]
    tensors, _ = inverse_store.load_inverse(path, stored_key)
    net = MLP(n_in, n_out, config.inverse_hidden, np.zeros(n_in), np.ones(n_in))
    try:
        net.load_state_dict(tensors, strict=True)
    except RuntimeError as e:
        raise inverse_store.InverseStoreError(
            f"{path}: its tensors do not fit this agent's inverse model ({str(e).splitlines()[0]})"
        ) from None
    net.eval()
    return InverseModel(net, None, env.action_space.low, env.action_space.high, invariant, explore_again=exploration)


def fit_map(
    method: CorrespondenceMethod, problem: AlignmentProblem, seed: int, protocol: str = DEFAULT_PROTOCOL
) -> StateMap | None:
    """Seed everything and fit ``method``'s state map on what ``protocol`` hands it (None for an
    oracle: it has no map). The map returned acts on the documented layout (an anonymous one is
    relabelled back); while the method fits and while its map runs, the package's dataset
    loaders (and, anonymous, the task lookup) are sealed (:mod:`xdio_bench.sealing`)."""
    seed_everything(seed)
    if getattr(method, "oracle", False):
        return None
    handed, relabelling = handed_problem(problem, protocol, seed, reads_hidden_data(method))
    if reads_hidden_data(method):
        with method_code():
            return method.fit(handed, seed=seed)
    seal = functools.partial(sealed, str(method.name), tasks=handed.protocol == "anonymous")
    with seal(), method_code():
        fitted = method.fit(handed, seed=seed)
    restored = fitted if relabelling is None else relabelling.restore(fitted)

    def sealed_map(body_states: np.ndarray) -> np.ndarray:
        with seal():
            return restored(body_states)

    return sealed_map


def handed_protocol(method: CorrespondenceMethod, protocol: str) -> str:
    """The protocol a run of ``method`` records: what its fit was handed."""
    return "named" if reads_hidden_data(method) else check_protocol(protocol)


@dataclass
class Imitation:
    """One inference task's imitation step: the demos BCO saw (mapped, or the oracle's own) and
    the policy it trained, with the agent env it trained in (the caller closes it)."""

    split: str
    demos: list[np.ndarray]
    policy: Policy
    env: Any
    mapped: list[np.ndarray] | None = None  # the map's output, state for state (demos before pacing)


def imitate(
    task: CrossDomainTask,
    problem: AlignmentProblem,
    hidden: HiddenData,
    state_map: StateMap | None,
    method_name: str,
    seed: int,
    config: BCOConfig,
    inverse: InverseModel,
    *,
    oracle: bool = False,
) -> Iterator[Imitation]:
    """BCO on every inference task in order, from one generator seeded by ``seed``: split j's
    policy depends on the splits before it, so this is the one way to reproduce any of them
    (``xdio-bench eval`` scores them, ``xdio-bench render`` films one)."""
    rng = stream(seed, SALT_BEHAVIOURAL_CLONING)  # BC's own stream, whatever the method drew
    pace = pace_ratio(problem.expert_proxy, problem.agent_proxy) if config.match_pace else 1.0
    for split in task.inference_splits:
        mapped = None
        if oracle:
            demos = hidden.agent_inference[split]
        else:
            demos = mapped = apply_map(state_map, problem, problem.expert_inference[split], method_name)
            if config.match_pace:  # the agent's own demos (oracle) are at its pace already
                demos = [retime(d, pace, problem.agent_structure) for d in mapped]
        env = task.make(domain="agent", task=split)
        body = env.unwrapped.state_structure.body
        policy, _ = bco(env, demos, inverse, body, config, seed, rng)
        yield Imitation(split, demos, policy, env, mapped)


@dataclass
class RunResult:
    method: str
    task: str
    seed: int
    status: str = "ok"
    error: str | None = None
    inference: dict[str, dict[str, Any]] = field(default_factory=dict)
    score: float | None = None
    success_rate: float | None = None
    progress: float | None = None  # the graded measure: mean fraction of the way closed (env.episode_progress)
    map_error: float | None = None
    fit_seconds: float | None = None
    total_seconds: float | None = None
    dataset_hashes: dict[str, str] = field(default_factory=dict)
    hidden_data: bool = False  # the benchmark handed the method's run the agent's hidden demos
    references_sha256: str | None = None  # digest of the task's reference returns it was scored with
    protocol: str | None = None  # what the method was handed: "anonymous" or "named" (None: before v2)
    protocol_version: int | None = None  # evaluation.anonymity.PROTOCOL_VERSION (None: version 1)
    # where it ran (seeding.host), filled in by the process that runs it: a Ray worker's own host
    host: dict[str, str | None] = field(default_factory=host)


def inference_record(env, episodes: list[Episode], reference: dict[str, Any]) -> dict[str, Any]:
    """One inference task's part of a run: every scored episode's return, success and progress
    (the fraction of the way closed, ``env.episode_progress``), their means, and the score
    normalised by ``reference`` (the split's random and expert returns). The leaderboard
    recomputes the means and the score from the lists."""
    returns = [e.episode_return for e in episodes]
    progress = [env.unwrapped.episode_progress(e.states) for e in episodes]
    return {
        "returns": returns,
        "successes": [e.success for e in episodes],
        "mean_return": float(np.mean(returns)),
        "success_rate": float(np.mean([e.success for e in episodes])),
        "score": normalised_score(
            float(np.mean(returns)), reference["random"]["mean_return"], reference["expert"]["mean_return"]
        ),
        "progress": progress,
        "mean_progress": float(np.mean(progress)),
    }


def run(
    method: CorrespondenceMethod,
    task: str | CrossDomainTask,
    seed: int,
    *,
    num_proxy: int | None = None,
    num_demos: int | None = None,
    config: BCOConfig | None = None,
    on_inference_done: Callable[[str], None] | None = None,
    protocol: str = DEFAULT_PROTOCOL,
) -> RunResult:
    """Fit ``method`` on ``task`` with ``seed`` (on what ``protocol`` hands it) and score the
    imitation of every inference task.

    A failing fit or map (an exception, SystemExit or a KeyboardInterrupt the method raised
    itself, a wrong shape, complex or NaN values) ends this run with ``status="failed"`` and
    its one-line reason; the caller goes on with the next run. The user's own Ctrl-C still ends
    the process (:func:`method_code`).
    """
    task = get_task(task) if isinstance(task, str) else task
    config = config or task_config(task)
    start = time.perf_counter()
    result = RunResult(
        method.name, task.env_id, seed, protocol=handed_protocol(method, protocol), protocol_version=PROTOCOL_VERSION
    )
    problem, hidden = build_problem(task, seed=seed, num_proxy=num_proxy, num_demos=num_demos)
    result.dataset_hashes = hidden.dataset_hashes
    references = load_references()["tasks"][task.env_id]
    result.references_sha256 = reference_digest(references)
    oracle = bool(getattr(method, "oracle", False))
    result.hidden_data = oracle
    try:
        fit_start = time.perf_counter()
        state_map = fit_map(method, problem, seed, protocol)
        result.fit_seconds = time.perf_counter() - fit_start
        inverse = inverse_model_for(task, seed, config)
        errors = []
        # Built once per run: compiling a model (Ant6's through mjcf) is not free.
        position_envs = (task.domain("expert").make(), task.domain("agent").make())
        for imitation in imitate(task, problem, hidden, state_map, method.name, seed, config, inverse, oracle=oracle):
            split, env = imitation.split, imitation.env
            if not oracle:  # the map's own error, state for state (before any pacing)
                err = map_error(
                    *position_envs, np.concatenate(problem.expert_inference[split]), np.concatenate(imitation.mapped)
                )
                if err is not None:
                    errors.append(err)
            episodes = evaluate_policy(env, imitation.policy, config.eval_episodes, seed)
            record = inference_record(env, episodes, references[split])
            env.close()
            if not all(np.isfinite(record["returns"])):
                raise MapError(
                    f"{method.name} on {task.env_id}: the imitation of the mapped demos "
                    f"gave a non-finite return on {split}"
                )
            result.inference[split] = record
            if on_inference_done:
                on_inference_done(split)
        result.score = float(np.mean([r["score"] for r in result.inference.values()]))
        result.success_rate = float(np.mean([r["success_rate"] for r in result.inference.values()]))
        result.progress = float(np.mean([r["mean_progress"] for r in result.inference.values()]))
        result.map_error = float(np.mean(errors)) if errors else None
    except MapError as e:
        result.status, result.error = "failed", str(e)
    except SealedError as e:
        result.status, result.error = "failed", f"on {task.env_id}: {e}"
    except MethodError as e:
        # e.g. identity where body dimensions differ: the entry does not apply to this task.
        result.status, result.error = "not-applicable", str(e)
    except Exception as e:
        raised = e.raised if isinstance(e, MethodExit) else e
        if raised is e and type(e).__module__.startswith("xdio_bench"):
            raise
        # The method's own fit raised (SystemExit too): its bug, reported and recorded, not a
        # crash of the run, nor of the sweep it is part of.
        where = traceback.extract_tb(raised.__traceback__)[-1]
        result.status = "failed"
        result.error = f"{method.name} on {task.env_id}: {describe(raised)} ({where.filename}:{where.lineno})"
    result.total_seconds = time.perf_counter() - start
    return result
