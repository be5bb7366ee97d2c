"""What the board needs to say whether a task measures correspondence: the graded measure
(``episode_progress``), the ceilings (``ground-truth`` on every task family), the tolerance
profile's distortions (``xdio-bench diagnose``) and the arena's symmetry (``rotate_states``)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.data.store import load_trajectories
from xdio_bench.envs.base import closed_fraction
from xdio_bench.evaluation.ceilings import (
    GroundTruthMap,
    arm_fingertip_motion,
    time_aligned_pairs,
    two_link_inverse_kinematics,
)
from xdio_bench.evaluation.diagnose import (
    DistortionError,
    check_distortion,
    distort,
    own_proxy_demos,
)
from xdio_bench.evaluation.problem import build_problem
from xdio_bench.evaluation.protocol import apply_map, map_error
from xdio_bench.pace import pace_ratio, rate_dims, retime
from xdio_bench.tasks import get_domain, get_task

runner = CliRunner()


# --- the graded measure -------------------------------------------------------------------


def test_closed_fraction_is_the_share_of_the_way_to_the_goal_radius():
    assert closed_fraction(5.0, 5.0, 0.5) == 0.0
    assert closed_fraction(5.0, 2.75, 0.5) == pytest.approx(0.5)
    assert closed_fraction(5.0, 0.4, 0.5) == 1.0  # inside the radius: done
    assert closed_fraction(5.0, 7.0, 0.5) == 0.0  # walked away: nothing closed, never negative


def test_progress_of_a_reach_follows_the_fingertip():
    env = get_domain("Reacher2").make("corner-NE")
    demo = load_trajectories("Reacher2", "corner-NE").states[0].astype(np.float64)
    assert env.episode_progress(demo) == 1.0  # an expert demo ends at the goal
    assert env.episode_progress(demo[:1].repeat(5, 0)) == 0.0  # standing still closes nothing
    half = env.episode_progress(demo[: len(demo) // 3])
    assert 0.0 < half < 1.0


def test_progress_of_the_letter_counts_vertices():
    env = get_domain("Reacher2").make("write-C")
    demo = load_trajectories("Reacher2", "write-C").states[0].astype(np.float64)
    assert env.episode_progress(demo) == 1.0
    goal = env.state_structure.goal
    switches = np.flatnonzero(np.any(demo[1:, goal] != demo[:-1, goal], axis=1)) + 1
    # cut just after the second vertex is reached: 2 of 5
    assert env.episode_progress(demo[: switches[1] + 1]) == pytest.approx(2 / 5)


@pytest.mark.parametrize("domain", ["Ant4", "HalfCheetah"])
def test_progress_of_a_walk_is_the_distance_closed(domain):
    env = get_domain(domain).make("arc-45")
    demo = load_trajectories(domain, "arc-45").states[0].astype(np.float64)
    assert env.episode_progress(demo) == 1.0
    assert env.episode_progress(demo[:1]) == 0.0
    assert 0.0 < env.episode_progress(demo[: len(demo) // 2]) < 1.0


def test_eval_records_progress_beside_every_return(tmp_path):
    import json

    out = tmp_path / "mm.json"
    result = runner.invoke(
        app,
        [
            "eval",
            "moment-matching",
            "--task",
            "V-R2R",
            "--seeds",
            "1",
            "--out",
            str(out),
            "--config",
            str(_tiny_config(tmp_path)),
        ],
    )
    assert result.exit_code == 0, result.output
    run = json.loads(out.read_text())["runs"][0]
    for split in run["inference"].values():
        assert len(split["progress"]) == len(split["returns"])
        assert all(0.0 <= p <= 1.0 for p in split["progress"])
    assert "progress" in result.output


def _tiny_config(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text("exploration_steps: 2000\ninverse_steps: 50\npolicy_steps: 50\neval_episodes: 3\n")
    return path


# --- the ceilings -------------------------------------------------------------------------


def test_two_link_inverse_kinematics_reaches_the_point_and_its_velocity():
    rng = np.random.default_rng(0)
    lengths = np.array([0.15, 0.15])
    angles = rng.uniform([-np.pi, 0.3], [np.pi, 2.5], (200, 2))  # elbow up, away from straight
    rates = rng.normal(0.0, 2.0, (200, 2))
    tip, velocity = arm_fingertip_motion(angles, rates, lengths)
    joints = two_link_inverse_kinematics(tip, velocity, lengths, elbow=1.0)
    tip2, velocity2 = arm_fingertip_motion(joints[:, :2], joints[:, 2:], lengths)
    assert np.allclose(tip2, tip, atol=1e-9)
    assert np.allclose(velocity2, velocity, atol=1e-3)
    assert np.allclose(joints[:, 1], angles[:, 1], atol=1e-9)  # the same elbow, so the same pose


def test_inverse_kinematics_stays_finite_at_the_straight_arm():
    tip = np.array([[0.3, 0.0], [0.31, 0.0], [0.0, 0.0]])  # at, beyond and inside full reach
    joints = two_link_inverse_kinematics(tip, np.array([[0.0, 0.1]] * 3), np.array([0.15, 0.15]), 1.0)
    assert np.all(np.isfinite(joints)) and np.abs(joints[:, 2:]).max() < 100


def test_the_m_r2r_ceiling_maps_fingertip_onto_fingertip():
    task = get_task("M-R2R")
    problem, _ = build_problem(task, seed=0)
    state_map = GroundTruthMap().fit(problem, seed=0)
    split = "inference-0"
    mapped = apply_map(state_map, problem, problem.expert_inference[split], "ground-truth")
    error = map_error(
        task.domain("expert").make(),
        task.domain("agent").make(),
        np.concatenate(problem.expert_inference[split]),
        np.concatenate(mapped),
    )
    assert error < 1e-4  # metres: the 3-link arm's fingertip, reached by the 2-link arm


def test_time_aligned_pairs_match_the_same_fraction_of_each_demo():
    expert = np.linspace(0.0, 1.0, 11)[:, None]  # 10 steps
    agent = np.zeros((6, 3))  # 5 steps
    x, y = time_aligned_pairs(expert, agent)
    assert x.shape == (6, 1) and y is agent
    assert np.allclose(x[:, 0], np.linspace(0.0, 1.0, 6))


# --- the tolerance profile's distortions --------------------------------------------------


@pytest.mark.parametrize("name", ["tempo", "tempo-0", "noise-0", "noise--1", "tempo-1.5x", "shuffle", ""])
def test_a_bad_distortion_is_refused(name):
    with pytest.raises(DistortionError):
        check_distortion(name)


def test_retime_keeps_the_path_and_rescales_the_rates():
    structure = get_domain("Reacher2").make().state_structure
    demo = load_trajectories("Reacher2", "corner-NE").states[0].astype(np.float64)
    slow = retime(demo, 1.5, structure)
    assert len(slow) == round(1.5 * (len(demo) - 1)) + 1
    assert np.allclose(slow[[0, -1], :2], demo[[0, -1], :2])  # same start and end pose
    assert np.allclose(slow[0, rate_dims(structure)], demo[0, rate_dims(structure)] / 1.5)
    assert np.array_equal(slow[:, structure.goal], np.repeat(demo[:1, structure.goal], len(slow), 0))


def test_rate_dims_are_the_velocities_of_every_body():
    assert list(rate_dims(get_domain("Reacher2").make().state_structure)) == [2, 3]
    ant = get_domain("Ant4").make().state_structure
    assert [ant.names[i] for i in rate_dims(ant)] == list(ant.names[15:29])


def test_noise_and_single_demo():
    structure = get_domain("Reacher2").make().state_structure
    demos = [d.astype(np.float64) for d in load_trajectories("Reacher2", "corner-NE").states[:20]]
    noisy = distort(demos, "noise-0.1", structure, np.random.default_rng(0))
    spread = np.concatenate(demos)[:, structure.body].std(0)
    added = np.concatenate(noisy)[:, structure.body] - np.concatenate(demos)[:, structure.body]
    assert np.allclose(added.std(0) / spread, 0.1, rtol=0.15)
    assert np.array_equal(np.concatenate(noisy)[:, structure.goal], np.concatenate(demos)[:, structure.goal])
    single = distort(demos, "single-demo", structure, np.random.default_rng(0))
    assert len(single) == len(demos) and all(np.array_equal(d, demos[0]) for d in single)


def test_own_proxy_rotated_lands_on_the_inference_task():
    for name, domain in (("V-R2R", "Reacher2"), ("M-A2A", "Ant4")):
        task = get_task(name)
        problem, _ = build_problem(task, seed=0)
        env = task.make(domain="agent", task="inference-0")
        demos = own_proxy_demos(task, problem, "inference-0", True, env)
        assert demos is not None and len(demos) == len(problem.agent_proxy["proxy-0"])
        own = load_trajectories(domain, task.domain_task("inference-0")).states[0]
        if domain == "Reacher2":  # the wall-E goal turned by 45 degrees is the corner-NE goal
            assert np.allclose(demos[0][0, -2:], own[0, -2:], atol=1e-6)
        else:  # the start turned onto the arc at 45 degrees
            angle = math.degrees(math.atan2(demos[0][0, 1], demos[0][0, 0]))
            assert abs(angle - 45.0) < 1.5 and abs(np.linalg.norm(demos[0][0, :2]) - 5.0) < 0.01
    write = get_task("V-R2W")
    problem, _ = build_problem(write, seed=0)
    assert own_proxy_demos(write, problem, "write-C", True, write.make(domain="agent")) is None


@pytest.mark.parametrize("domain,task", [("Reacher2", "wall-E"), ("Ant4", "arc-0")])
def test_a_rotated_state_steps_to_the_rotated_next_state(domain, task):
    """The arena's symmetry is one of the physics: the same action from a turned state gives
    the turned next state."""
    env = get_domain(domain).make(task)
    states = load_trajectories(domain, task).states[0].astype(np.float64)
    action = load_trajectories(domain, task).actions[0][0]
    turned = env.rotate_states(states[:2], 0.7)
    env.reset(seed=0)
    env.set_body_state(turned[0, env.state_structure.body], goal=turned[0, env.state_structure.goal])
    observed, *_ = env.step(action)
    body = env.state_structure.body
    assert np.allclose(observed[body], turned[1, body], atol=1e-5)


def test_diagnose_refuses_a_bad_distortion_in_one_line_and_writes_nothing(tmp_path):
    result = runner.invoke(app, ["diagnose", "V-R2R", "--distortion", "tempo-99", "--out", str(tmp_path / "t")])
    assert result.exit_code == 2 and len(result.output.strip().splitlines()) == 1, result.output
    assert "tempo-99" in result.output and not (tmp_path / "t").exists()
    result = runner.invoke(app, ["diagnose", "V-R2R", "--split", "inference-9", "--out", str(tmp_path / "t")])
    assert result.exit_code == 2 and "inference-9" in result.output and not (tmp_path / "t").exists()


@pytest.mark.slow
def test_as_is_is_self_demo_and_the_profile_file_recomputes(tmp_path):
    """``as-is`` on every inference task is the protocol's self-demo run, episode for episode."""
    import json

    from xdio_bench.evaluation.protocol import run
    from xdio_bench.references import SelfDemo

    result = runner.invoke(app, ["diagnose", "D-R2R", "--distortion", "as-is", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    profile = json.loads((tmp_path / "D-R2R.json").read_text())
    assert profile["dataset_hashes"] == _shipped_profile_hashes("D-R2R")
    reference = run(SelfDemo(), "D-R2R", 0)
    for split, row in profile["distortions"]["as-is"].items():
        assert row["returns"] == reference.inference[split]["returns"]


# --- the tolerance table on the board -----------------------------------------------------


def _profile(task="xDIO/V-R2R-v0", returns=(-5.0, -4.0)):
    row = {"returns": list(returns), "successes": [True, False], "progress": [1.0, 0.5]}
    return {
        "task": task,
        "seed": 0,
        "splits": ["inference-0"],
        "config": {"alpha_iterations": 0},
        "distortions": {"as-is": {"inference-0": row}, "tempo-1.5": {"inference-0": dict(row)}},
    }


def test_the_board_recomputes_a_tolerance_profile_and_lists_a_bad_one(tmp_path):
    import json

    from xdio_bench.data.store import load_references
    from xdio_bench.evaluation.scoring import normalised_score
    from xdio_bench.leaderboard.tolerance import tolerance

    folder = tmp_path / "tolerance"
    folder.mkdir()
    (folder / "V-R2R.json").write_text(json.dumps(_profile()))
    bad = {
        "unknown-task.json": _profile(task="xDIO/Q-R2R-v0"),
        "bad-distortion.json": {**_profile(), "distortions": {"tempo-99": _profile()["distortions"]["as-is"]}},
        "nan.json": "NaN",
    }
    for name, body in bad.items():
        (folder / name).write_text(body if isinstance(body, str) else json.dumps(body))
    found, invalid = tolerance(tmp_path)
    ref = load_references()["tasks"]["xDIO/V-R2R-v0"]["inference-0"]
    want = normalised_score(-4.5, ref["random"]["mean_return"], ref["expert"]["mean_return"])
    assert found["V-R2R"]["rows"]["as-is"]["score"] == pytest.approx(want)  # from the returns, not a claim
    assert found["V-R2R"]["rows"]["tempo-1.5"]["progress"] == pytest.approx(0.75)
    assert found["V-R2R"]["datasets_recorded"] is False  # a profile older than the field: shown, marked
    assert set(invalid) == set(bad)
    assert "Q-R2R" in invalid["unknown-task.json"] and "tempo-99" in invalid["bad-distortion.json"]


def _shipped_profile_hashes(task="V-R2R"):
    from xdio_bench.data.store import shipped_hashes
    from xdio_bench.evaluation.diagnose import profile_dataset_keys
    from xdio_bench.tasks import get_task

    shipped = shipped_hashes()
    return {k: shipped[k] for k in sorted(profile_dataset_keys(get_task(task), 0))}


def test_the_board_checks_the_datasets_a_profile_records(tmp_path):
    """A profile that records its datasets is shown only if they are the shipped files: one made
    on a rebuilt file, or naming too few, is listed as invalid."""
    import json

    from xdio_bench.leaderboard.tolerance import UNRECORDED_PROFILE, _tolerance_lines, tolerance

    hashes = _shipped_profile_hashes()
    # the agent's (Reacher2's) inference and proxy files, not the expert's
    assert set(hashes) == {
        f"Reacher2/{kind}-{d}.npz" for kind, ds in (("corner", ("NE", "NW", "SE", "SW")), ("wall", "ENSW")) for d in ds
    }
    key = sorted(hashes)[0]
    cases = {
        "good.json": hashes,
        "rebuilt.json": {**hashes, key: "0" * 64},
        "short.json": {k: v for k, v in hashes.items() if k != key},
    }
    folder = tmp_path / "tolerance"
    folder.mkdir()
    for name, recorded in cases.items():
        (folder / name).write_text(json.dumps({**_profile(), "dataset_hashes": recorded}))
    (folder / "unrecorded.json").write_text(json.dumps(_profile()))
    found, invalid = tolerance(tmp_path)
    assert set(found) == {"good", "unrecorded"} and found["good"]["datasets_recorded"] is True
    assert f"was made on a {key} that is not the one this benchmark ships" in invalid["rebuilt.json"]
    assert f"dataset_hashes lacks {key}, a file the profile reads" in invalid["short.json"]
    lines = _tolerance_lines(tmp_path)
    assert any(line.startswith("| good | ") for line in lines) and any(
        line.startswith("| unrecorded ° | ") for line in lines
    )
    assert UNRECORDED_PROFILE in lines


def test_diagnose_refuses_to_resume_a_profile_of_another_setting(tmp_path):
    import json

    (tmp_path / "V-R2R.json").write_text(json.dumps({**_profile(), "seed": 3}))
    result = runner.invoke(app, ["diagnose", "V-R2R", "--distortion", "as-is", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "another setting" in result.output, result.output
    assert json.loads((tmp_path / "V-R2R.json").read_text())["seed"] == 3  # nothing lost


def test_diagnose_refuses_to_resume_a_profile_of_other_datasets(tmp_path):
    """Resuming adds distortions to a profile only when it was made on this data root's files."""
    import json

    from xdio_bench.evaluation.bco import task_config
    from xdio_bench.tasks import get_task

    config = json.loads(json.dumps(task_config(get_task("V-R2R")).to_dict()))
    hashes = _shipped_profile_hashes()
    for recorded in (None, {**hashes, sorted(hashes)[0]: "0" * 64}):
        held = {**_profile(), "config": config, "splits": ["inference-0"]}
        if recorded is not None:
            held["dataset_hashes"] = recorded
        body = json.dumps(held)
        (tmp_path / "V-R2R.json").write_text(body)
        result = runner.invoke(
            app, ["diagnose", "V-R2R", "--split", "inference-0", "--distortion", "noise-0.1", "--out", str(tmp_path)]
        )
        assert result.exit_code == 2 and "was made on other datasets" in result.output, result.output
        assert (tmp_path / "V-R2R.json").read_text() == body  # nothing lost


@pytest.mark.parametrize("body", ["{not json", "[1, 2]", '{"task": "xDIO/V-R2R-v0", "distortions": 7}', "NaN"])
def test_diagnose_refuses_a_malformed_profile_to_resume_naming_it(tmp_path, body):
    target = tmp_path / "V-R2R.json"
    target.write_text(body)
    result = runner.invoke(app, ["diagnose", "V-R2R", "--distortion", "as-is", "--out", str(tmp_path)])
    assert result.exit_code == 2 and len(result.output.strip().splitlines()) == 1, result.output
    assert "V-R2R.json" in result.output and "Traceback" not in result.output
    assert target.read_text() == body  # nothing overwritten


def test_the_shipped_board_says_which_tasks_test_correspondence():
    """The headroom rule on the shipped entries: the camera tasks, M-R2R and the v1 legs test
    correspondence; the paper's V-R2R, V-R2W and D-R2R do not (a shift, the identity solve them),
    nor do the v0 legs (no state map, not even the privileged ceiling, gets near 0.3)."""
    from pathlib import Path

    from xdio_bench.leaderboard.board import collect, headroom

    room = headroom(collect(Path(__file__).parent.parent / "leaderboard"), "named")
    verdict = {task.split("/")[1].removesuffix("-v0"): row.tests_correspondence for task, row in room.items()}
    # named track: the maps that read names close VC-R2R's and M-R2R's headroom (issue 30)
    assert verdict == {
        "D-R2R": False,
        "V-R2R": False,
        "V-R2W": False,
        "VC-R2R": False,
        "VC-R2W": True,
        "M-R2R": False,
        "M-A2A": False,
        "M-A2C": False,
        "M-A2A-v1": True,
        "M-A2C-v1": True,
    }
    assert all(room[t].ceiling_from == "ground-truth" for t in room)
    assert room["xDIO/M-R2R-v0"].best_no_learning == "joint-reading"
    # anonymous track: the relabelling tasks are let back in (identity, moment-matching shuffled)
    anonymous = headroom(collect(Path(__file__).parent.parent / "leaderboard"), "anonymous")
    assert all(anonymous[f"xDIO/{t}-v0"].tests_correspondence for t in ("D-R2R", "V-R2R", "V-R2W"))
    assert room["xDIO/M-A2A-v0"].ceiling < 0.3 and room["xDIO/M-A2C-v0"].ceiling < 0.3
    assert room["xDIO/M-A2A-v1"].ceiling >= 0.8 and room["xDIO/M-A2C-v1"].ceiling >= 0.8
    assert room["xDIO/M-A2C-v1"].best_no_learning == "proxy-replay"  # the cheetah's forward runs
    assert sum(row.tests_correspondence for row in room.values()) == 3  # VC-R2W and the v1 legs


@pytest.mark.slow
def test_diagnose_resumes_a_profile_of_the_same_setting(tmp_path):
    import json

    args = ["diagnose", "V-R2R", "--split", "inference-0", "--out", str(tmp_path)]
    assert runner.invoke(app, [*args, "--distortion", "single-demo"]).exit_code == 0
    first = json.loads((tmp_path / "V-R2R.json").read_text())["distortions"]["single-demo"]
    result = runner.invoke(app, [*args, "--distortion", "single-demo", "--distortion", "noise-0.1"])
    assert result.exit_code == 0, result.output
    held = json.loads((tmp_path / "V-R2R.json").read_text())["distortions"]
    assert set(held) == {"single-demo", "noise-0.1"} and held["single-demo"] == first
    assert "single-demo inference-0 done" not in result.output  # kept, not rerun


# --- pace, the v1 legs' lookups ---------------------------------------------------------------


def test_pace_ratio_is_the_agents_proxy_length_over_the_experts():
    problem, _ = build_problem("M-A2A-v1", seed=0)
    ratio = pace_ratio(problem.expert_proxy, problem.agent_proxy)
    lengths = {
        side: np.mean([len(d) - 1 for ds in demos.values() for d in ds])
        for side, demos in (("e", problem.expert_proxy), ("a", problem.agent_proxy))
    }
    assert ratio == pytest.approx(lengths["a"] / lengths["e"]) and 0.7 < ratio < 0.8  # Ant4 is faster
    with pytest.raises(ValueError, match="proxy task"):
        pace_ratio({"proxy-0": []}, {"proxy-1": []})


def test_match_pace_is_recorded_only_where_it_is_on():
    from xdio_bench.evaluation.bco import task_config
    from xdio_bench.tasks import get_task

    assert not task_config(get_task("M-A2A-v1")).match_pace  # no task turns it on (docs/headroom.md)
    assert "match_pace" not in task_config(get_task("M-A2A")).to_dict()  # older results read as before
    assert task_config(get_task("M-A2A-v1"), match_pace=True).to_dict()["match_pace"] is True


def test_the_imitation_step_walks_mapped_demos_at_the_agents_pace():
    from xdio_bench.evaluation import protocol
    from xdio_bench.evaluation.bco import task_config
    from xdio_bench.tasks import get_task

    task = get_task("M-A2A-v1")
    problem, hidden = build_problem(task, seed=0, num_demos=3)
    seen = []
    original = protocol.bco

    class Seen(Exception):
        pass

    def spy(env, demos, *args, **kwargs):
        seen.append([len(d) for d in demos])
        raise Seen

    protocol.bco = spy
    try:
        zeros = lambda s: np.zeros((len(s), problem.agent_structure.body_dim))  # noqa: E731
        with pytest.raises(Seen):
            next(protocol.imitate(task, problem, hidden, zeros, "zeros", 0, task_config(task, match_pace=True), None))
    finally:
        protocol.bco = original
    ratio = pace_ratio(problem.expert_proxy, problem.agent_proxy)
    expected = [round(ratio * (len(d) - 1)) + 1 for d in problem.expert_inference["inference-0"]]
    assert seen == [expected]


def test_the_v1_ceiling_hands_bco_rank_paired_hidden_agent_demos():
    problem, _ = build_problem("M-A2A-v1", seed=0, num_demos=5)
    mapped = apply_map(
        GroundTruthMap().fit(problem, seed=0), problem, problem.expert_inference["inference-0"], "ground-truth"
    )
    hidden = load_trajectories("Ant4", "detour-45").states
    for demo, out in zip(problem.expert_inference["inference-0"], mapped):
        assert len(out) == len(demo)  # the expert's time course
        starts = [np.abs(np.asarray(h[0, :15], np.float64) - out[0, :15]).max() for h in hidden]
        assert min(starts) < 1e-6  # it starts in the pose of one of the agent's own hidden demos
        assert np.linalg.norm(out[-1, :2]) < 0.5  # and ends at the goal


def test_proxy_replay_turns_the_agents_proxy_demos_onto_each_expert_start():
    from xdio_bench.references import ProxyReplay, start_bearing

    problem, _ = build_problem("M-A2A", seed=0, num_demos=4)
    demos = problem.expert_inference["inference-1"]  # arc-135
    mapped = apply_map(ProxyReplay().fit(problem, seed=0), problem, demos, "proxy-replay")
    for demo, out in zip(demos, mapped):
        assert len(out) == len(demo)
        assert start_bearing(out[0], problem.agent_structure) == pytest.approx(
            start_bearing(demo[0], problem.expert_structure), abs=1e-6
        )
        assert np.linalg.norm(out[-1, :2]) < 0.5  # a proxy walk to the centre, turned
    # on the arms: the agent's wall reaches turned about the base onto each corner goal, so the
    # replayed fingertip ends at the corner (a wall reach left unturned ends 45° off it)
    from xdio_bench.tasks import get_task

    arm, _ = build_problem("V-R2R", seed=0, num_demos=3)
    reacher = get_task("V-R2R").domain("agent").make()
    for split, corners in arm.expert_inference.items():
        for demo, out in zip(corners, apply_map(ProxyReplay().fit(arm, seed=0), arm, corners, "proxy-replay")):
            tip = reacher.task_space_position(out[-1:, arm.agent_structure.body])[0]
            assert len(out) == len(demo) and np.linalg.norm(tip - out[-1, arm.agent_structure.goal]) < 0.03, split


def test_a_paced_run_scores_and_measures_its_map_state_for_state():
    from xdio_bench.evaluation.bco import task_config
    from xdio_bench.evaluation.protocol import run
    from xdio_bench.methods import resolve_method
    from xdio_bench.tasks import get_task

    task = get_task("M-A2A-v1")
    tiny = task_config(task, exploration_steps=400, inverse_steps=5, policy_steps=5, eval_episodes=1, match_pace=True)
    result = run(resolve_method("ground-truth"), task, 0, num_demos=2, config=tiny)
    assert result.status == "ok", result.error
    # torso on torso, state for state before pacing: the privileged map's error is a fraction of a
    # random linear map's (metres; 1.2 against 4.5 on these two demos a task)
    floor = run(resolve_method("random"), task, 0, num_demos=2, config=tiny)
    assert result.map_error is not None and floor.map_error is not None
    assert result.map_error < floor.map_error / 2
