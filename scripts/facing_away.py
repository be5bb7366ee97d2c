"""A measurement for docs/headroom.md (the legs, point 5): Ant4 inference starts facing AWAY
from the goal (start_yaw_offset = pi) on arc-45, seed 0, one inference task. The experts' success
and tempo there, self-demo (the ceiling of a trajectory-level map) and the agent's own proxy demos
turned by the arena's symmetry (the learning-free trajectory reference). About 15 CPU-minutes:
`python scripts/facing_away.py`."""

import json
import math
import time

import numpy as np

from xdio_bench.data.store import load_trajectories
from xdio_bench.evaluation.bco import Transitions, bco, default_config, evaluate_policy, explore, fit_inverse_model
from xdio_bench.evaluation.scoring import normalised_score
from xdio_bench.experts import get_expert
from xdio_bench.rollout import random_policy, run_episode
from xdio_bench.seeding import seed_everything
from xdio_bench.tasks import get_domain

seed = 0
seed_everything(seed)
out = {}


def make(domain="Ant4", task="arc-45", yaw=math.pi):
    return get_domain(domain).make(task, start_yaw_offset=yaw)


def expert_demos(domain, yaw, n, base):
    env, ex = make(domain, yaw=yaw), get_expert(domain)
    kept, steps, tried = [], [], 0
    i = 0
    while len(kept) < n and tried < 3 * n:
        noise = np.random.default_rng([base, i])
        tried += 1
        e = run_episode(env, lambda obs, noise=noise: ex.act(env, noise), base + i)
        i += 1
        if e.success:
            kept.append(e.states)
            steps.append(e.length)
    return kept, len(kept) / tried, float(np.mean(steps))


t0 = time.time()
for domain in ("Ant4", "Ant6"):
    d, rate, steps = expert_demos(domain, math.pi, 50, 7_000_000)
    out[f"{domain}_away_expert"] = {"success": rate, "mean_steps": steps}
    print(domain, "away expert", rate, steps, flush=True)
demos, _, _ = expert_demos("Ant4", math.pi, 200, 8_000_000)
env = make()
ex = get_expert("Ant4")
refs = {}
for name in ("random", "expert"):
    rets = []
    for i in range(20):
        s = 1_000_000 + i
        pol = random_policy(env, s) if name == "random" else (lambda obs, n=np.random.default_rng(s): ex.act(env, n))
        rets.append(run_episode(env, pol, s).episode_return)
    refs[name] = float(np.mean(rets))
out["references"] = refs
print("refs", refs, flush=True)
config = default_config("locomotion")
body = env.state_structure.body
data = Transitions.from_episodes(explore(env, config.exploration_steps, seed), body)
inverse = fit_inverse_model(data, env, config, np.random.default_rng([seed, 0x1D]))
print("inverse done", time.time() - t0, flush=True)
proxy = [np.asarray(x, np.float64) for x in load_trajectories("Ant4", "arc-0").states]
rotated = [env.rotate_states(x, math.pi / 4) for x in proxy]
for name, ds in (("self-demo (away demos)", demos), ("own-proxy-rotated", rotated)):
    rng = np.random.default_rng([seed, 0xBC0])
    policy, _ = bco(env, ds, inverse, body, config, seed, rng)
    eps = evaluate_policy(env, policy, config.eval_episodes, seed)
    rets = [e.episode_return for e in eps]
    out[name] = {
        "score": normalised_score(float(np.mean(rets)), refs["random"], refs["expert"]),
        "success": float(np.mean([e.success for e in eps])),
        "progress": float(np.mean([env.episode_progress(e.states) for e in eps])),
    }
    print(name, out[name], time.time() - t0, flush=True)
print(json.dumps(out, indent=1))
