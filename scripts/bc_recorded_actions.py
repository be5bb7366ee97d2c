"""A measurement for docs/headroom.md ("v1", M-A2A-v1's self-demo): behavioural cloning on the
Ant4's own detour demos with the actions recorded with them, instead of BCO's inverse-model
labels. Same policy settings (the locomotion BCOConfig), the protocol's BC stream and evaluation
seeds, every demo of every inference task; so it differs from the board's self-demo run only
in the labels, and says how much of self-demo's shortfall is the inverse model's. About 4
CPU-minutes a seed: `python scripts/bc_recorded_actions.py 0 1 … 9`; each seed is written (atomically)
to docs/measurements/bc-recorded-actions-M-A2A-v1/seed-N.json, and a seed already there is skipped.
The seeds recorded there were run on the 200-demo detour files that v1 shipped before its 400-demo
ones (each seed file names their sha256; `git log -- xdio_bench/data/files/Ant4/detour-45.npz`)."""

import sys
import time
from pathlib import Path

import numpy as np
import torch

from xdio_bench._io import atomic_write_json
from xdio_bench.data.store import load_references, load_trajectories
from xdio_bench.evaluation.bco import Policy, evaluate_policy, fit_regression, task_config
from xdio_bench.evaluation.protocol import inference_record
from xdio_bench.seeding import SALT_BEHAVIOURAL_CLONING, stream
from xdio_bench.tasks import get_task

OUT = Path(__file__).resolve().parents[1] / "docs/measurements/bc-recorded-actions-M-A2A-v1"
torch.set_num_threads(1)
task = get_task("M-A2A-v1")
config = task_config(task)
references = load_references()["tasks"][task.env_id]
OUT.mkdir(parents=True, exist_ok=True)
for seed in map(int, sys.argv[1:]):
    out = OUT / f"seed-{seed}.json"
    if out.exists():
        continue
    start = time.time()
    rng = stream(seed, SALT_BEHAVIOURAL_CLONING)  # split j's fit follows split j-1's, as in the protocol
    inference, dataset_hashes = {}, {}
    for split in task.inference_splits:
        demos = load_trajectories(task.agent, task.domain_task(split))
        dataset_hashes[task.domain_task(split)] = demos.sha256
        states = np.concatenate([s[:-1] for s in demos.states]).astype(np.float64)
        env = task.make(domain="agent", task=split)
        low, high = env.action_space.low, env.action_space.high
        actions = np.clip(np.concatenate(demos.actions).astype(np.float64), low, high)
        model = fit_regression(
            states, actions, config.policy_hidden, config.policy_steps, config.learning_rate, config.batch_size, rng
        )
        episodes = evaluate_policy(env, Policy(model, low, high), config.eval_episodes, seed)
        inference[split] = inference_record(env, episodes, references[split])  # as a board run records it
        env.close()
    doc = {
        "task": task.env_id,
        "seed": seed,
        "labels": "recorded actions",
        "config": config.to_dict(),
        "dataset_hashes": dataset_hashes,
        "score": float(np.mean([r["score"] for r in inference.values()])),
        "inference": inference,
        "seconds": time.time() - start,
    }
    atomic_write_json(out, doc, strict=True)
    print(seed, round(doc["score"], 3), flush=True)
