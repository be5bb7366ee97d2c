"""Hashes of what the legged bodies and their experts compute, to show a refactor moved nothing:

    python scripts/legged_fingerprint.py      (about 20 s; compare its output before and after)

STEP: every step's observation, reward, flags and info terms on every legged task (60 steps of
seeded random actions, 120 of the noisy expert), and each episode's progress. BATCH: the rewards
and flags recomputed from the recorded states (``rewards_from_states``). EXPERTS: every domain's
expert id and a two-demo dataset of four legged tasks. Equal hashes mean bit-identical results
on this host; hashes are comparable only between hosts of one CPU capability."""

import hashlib

import numpy as np

from xdio_bench.data import builder
from xdio_bench.experts import get_expert
from xdio_bench.seeding import dataset_seed
from xdio_bench.tasks import DOMAINS

INFO = ("distance", "is_success", "fallen", "via_passed")
step_hash, batch_hash, expert_hash = hashlib.sha256(), hashlib.sha256(), hashlib.sha256()


def feed(h, x) -> None:
    h.update(np.ascontiguousarray(np.asarray(x, dtype=np.float64)).tobytes())


for name in ("Ant4", "Ant6", "HalfCheetah"):
    expert = get_expert(name, noise_std=0.1)
    for task in DOMAINS[name].tasks:
        for mode, steps in (("random", 60), ("expert", 120)):
            env = DOMAINS[name].make(task)
            obs, _ = env.reset(seed=11)
            env.action_space.seed(11)
            rng = np.random.default_rng(11)
            states, actions = [obs], []
            for _ in range(steps):
                action = env.action_space.sample() if mode == "random" else expert.act(env, rng)
                obs, reward, terminated, truncated, info = env.step(action)
                states.append(obs)
                actions.append(action)
                feed(step_hash, obs)
                feed(step_hash, [reward, terminated, truncated])
                feed(step_hash, [v for k, v in sorted(info.items()) if k.startswith("reward_") or k in INFO])
                if terminated or truncated:
                    break
            rewards, terminated, truncated = env.rewards_from_states(np.array(states), np.array(actions))
            feed(batch_hash, rewards)
            feed(batch_hash, [terminated, truncated])
            feed(step_hash, [env.episode_progress(np.array(states))])
for name in DOMAINS:
    expert_hash.update(get_expert(name).expert_id.encode())
for name, task in (("Ant4", "detour-45"), ("Ant6", "arc-0"), ("HalfCheetah", "overshoot-45"), ("HalfCheetah", "arc-0")):
    expert_hash.update(builder.generate(name, task, dataset_seed(name, task), 2)[0])
print("STEP", step_hash.hexdigest())
print("BATCH", batch_hash.hexdigest())
print("EXPERTS", expert_hash.hexdigest())
