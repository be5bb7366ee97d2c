"""The seed table (xdio_bench/seeding.py): which episodes each use resets, and which must not meet."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from xdio_bench import seeding
from xdio_bench.evaluation.bco import BCOConfig, default_config, evaluate_policy
from xdio_bench.rollout import RandomPolicy, evaluate
from xdio_bench.tasks import get_domain

ROOT = Path(__file__).resolve().parents[1]
N_FIXED = 100  # the references' and the experts' episodes per task
SEEDS = range(100)  # run seeds the disjointness is claimed for (the board ranks 0..9)
# The most episodes one exploration may run before it reaches BCO(α)'s episodes, 5 000 in.
# Measured at seed 0: Reacher2 536 episodes (50 000 steps, shortest 16), Ant4 2 437 (200 000
# steps; random ants fall, the shortest after 9 steps), HalfCheetah 500 (it cannot fall).
MAX_EXPLORATION_EPISODES = seeding.BCO_ALPHA_OFFSET


def band(seeds) -> set[int]:
    return set(seeds)


def bco_evaluation_band(config: BCOConfig) -> set[int]:
    return set().union(*(seeding.bco_evaluation_seeds(s, config.eval_episodes) for s in SEEDS))


def exploration_band() -> set[int]:
    return {seeding.bco_exploration_seed(s, i) for s in SEEDS for i in range(MAX_EXPLORATION_EPISODES)}


def alpha_band(config: BCOConfig, rounds: int = 3) -> set[int]:
    per_round = seeding.BCO_ALPHA_ROUND_STRIDE
    return {seeding.bco_alpha_seed(s, r, i) for s in SEEDS for r in range(rounds) for i in range(per_round)}


@pytest.mark.parametrize("family", ["reacher", "locomotion"])
def test_the_bands_that_must_not_meet_are_disjoint(family):
    """References, the expert's bar, BCO's evaluation, its exploration and BCO(α)'s episodes are
    five disjoint sets of reset seeds for every run seed 0..99: a score is never measured on the
    episodes its references, its expert's bar or its own training data came from."""
    config = default_config(family)
    bands = {
        "references": band(seeding.reference_seeds(N_FIXED)),
        "expert bar": band(seeding.expert_evaluation_seeds(N_FIXED)),
        "BCO evaluation": bco_evaluation_band(config),
        "BCO exploration": exploration_band(),
        "BCO(alpha)": alpha_band(config),
    }
    names = list(bands)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            assert not bands[a] & bands[b], f"{a} and {b} share reset seeds"


def test_expert_selection_shares_only_seed_0s_evaluation_episodes():
    """The one overlap, kept because removing it would change every shipped locomotion score
    (docs/specification.md §7): PPO candidate selection's episodes are BCO's evaluation episodes
    of run seed 0, and no other seed's, and never the bar's."""
    selection = band(seeding.expert_evaluation_seeds(N_FIXED, seeding.EXPERT_SELECTION_SEED))
    assert not selection & band(seeding.expert_evaluation_seeds(N_FIXED))
    for family in ("reacher", "locomotion"):
        n = default_config(family).eval_episodes
        assert selection & band(seeding.bco_evaluation_seeds(0, n)) == band(seeding.bco_evaluation_seeds(0, n))
        assert not selection & set().union(*(seeding.bco_evaluation_seeds(s, n) for s in SEEDS[1:]))


def test_arm_exploration_fits_its_band():
    """The arms' exploration (50 000 random steps) stays below the BCO(α) offset of its seed."""
    from xdio_bench.evaluation.bco import explore

    env = get_domain("Reacher2").make("corner-NE")
    episodes = explore(env, BCOConfig().exploration_steps, seed=0)
    assert len(episodes) < seeding.BCO_ALPHA_OFFSET


def test_salts_are_distinct_and_give_distinct_streams():
    assert len(seeding.SALTS) > 1 and len(set(seeding.SALTS.values())) == len(seeding.SALTS)
    first = {name: seeding.stream(7, salt).integers(2**63) for name, salt in seeding.SALTS.items()}
    assert len(set(first.values())) == len(first)
    assert np.random.default_rng(7).integers(2**63) not in first.values()


def test_no_salt_or_seed_band_is_written_outside_the_table():
    """Every ``default_rng([seed, <int literal>])`` and ``X_000_000`` seed base lives in seeding.py."""
    offenders = []
    for path in [*ROOT.joinpath("xdio_bench").rglob("*.py"), *ROOT.joinpath("baselines").rglob("*.py")]:
        if path.name == "seeding.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if (
                isinstance(node, ast.Call)
                and getattr(node.func, "attr", None) == "default_rng"
                and node.args
                and isinstance(node.args[0], ast.List)
                and any(isinstance(e, ast.Constant) and isinstance(e.value, int) for e in node.args[0].elts)
            ):
                offenders.append(f"{path.name}:{node.lineno}")
            if (
                isinstance(node, ast.Constant)
                and isinstance(node.value, int)
                and node.value in (1_000_000, 2_000_000, 3_000_000, 4_000_000)
            ):
                offenders.append(f"{path.name}:{node.lineno}")
    assert not offenders


def test_evaluation_resets_each_episode_with_its_seed():
    """``evaluate`` gives episode i what ``run_episode`` with seed i gives, whatever ran before:
    the random policy's actions come from the episode's seed, not from a shared generator."""
    env = get_domain("Reacher2").make("corner-NE")
    seeds = [11, 12, 13]
    together = evaluate(env, RandomPolicy(env), seeds)
    alone = evaluate(env, RandomPolicy(env), [13])
    np.testing.assert_array_equal(together[2].actions, alone[0].actions)
    np.testing.assert_array_equal(together[2].states, alone[0].states)
    assert together[0].episode_return != together[1].episode_return


def test_bco_evaluation_uses_its_seed_band():
    env = get_domain("Reacher2").make("corner-NE")
    zero = np.zeros(env.action_space.shape)
    episodes = evaluate_policy(env, lambda obs: zero, 2, seed=3)
    start = seeding.BCO_EVALUATION_SEED + seeding.RUN_STRIDE * 3
    expected = evaluate(env, lambda obs: zero, [start, start + 1])
    for got, want in zip(episodes, expected):
        np.testing.assert_array_equal(got.states, want.states)


def test_the_table_is_what_the_shipped_data_was_built_with():
    """Every shipped file's recorded generator seed is ``dataset_seed`` of its name, and the
    references record the reference band's start: the table describes the data, not a wish."""
    from xdio_bench.data.store import SHIPPED_ROOT, load_manifest, load_references

    for entry in load_manifest(SHIPPED_ROOT)["files"].values():
        assert entry["seed"] == seeding.dataset_seed(entry["domain"], entry["task"])
    for task_refs in load_references(SHIPPED_ROOT)["tasks"].values():
        assert {row["seed"] for row in task_refs.values()} == {seeding.REFERENCE_SEED}


def test_seed_everything_runs_blas_and_torch_on_one_thread():
    """One thread for numpy's BLAS too: a method's linear algebra must not depend on the core count."""
    import subprocess
    import sys

    code = (
        "import numpy, torch, threadpoolctl; from xdio_bench.seeding import seed_everything; "
        "seed_everything(0); print(torch.get_num_threads(), "
        "sorted({p['num_threads'] for p in threadpoolctl.threadpool_info()}))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split(None, 1) == ["1", "[1]\n"]


def test_a_run_s_host_records_the_cpu_vendor_and_model(monkeypatch):
    """MKL dispatches by vendor and processor generation as well as vector unit, so a host
    record names the CPU: read from /proc/cpuinfo where there is one (x86 and ARM spell the
    fields differently), the first processor's block."""
    import builtins
    import io

    record = seeding.host()
    assert set(record) >= {"cpu_capability", "cpu_vendor", "cpu_model", "blas", "machine", "torch", "numpy", "mujoco"}
    if Path("/proc/cpuinfo").exists():
        assert record["cpu_vendor"] and record["cpu_vendor"] in Path("/proc/cpuinfo").read_text(errors="replace")
    real_open = builtins.open
    for text, identity in (
        (
            "processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC\n\nprocessor\t: 1\nvendor_id\t: Other\n",
            ("AuthenticAMD", "AMD EPYC"),
        ),
        ("processor\t: 0\nCPU implementer\t: 0x41\nCPU part\t: 0xd0c\n", ("0x41", "0xd0c")),
        ("vendor_id\t: " + "V" * 50 + "\nmodel name\t: " + "M" * 200 + "\n", ("V" * 40, "M" * 120)),
    ):
        monkeypatch.setattr(
            builtins,
            "open",
            lambda path, *a, _t=text, **k: io.StringIO(_t) if path == "/proc/cpuinfo" else real_open(path, *a, **k),
        )
        assert seeding.cpu_identity() == identity
