#!/usr/bin/env python
"""Classify the failed episodes of a locomotion expert (the bar's seeded episodes, demo noise):
a fall above the band (torso z > 1.0), below it (z < 0.2), a flip (up-vector z < 0), or a timeout.

    python scripts/expert_failures.py Ant6 --task arc-0 --task arc-45 --task arc-90
    python scripts/expert_failures.py Ant6 --weights runs/Ant6/candidates/step_03200000.safetensors
"""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path

import numpy as np

from xdio_bench.experts import DEMO_NOISE_STD
from xdio_bench.experts.locomotion import get_locomotion_expert, load_expert
from xdio_bench.seeding import EXPERT_EVALUATION_SEED as EVAL_SEED
from xdio_bench.tasks import get_domain


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("domain")
    parser.add_argument("--task", action="append", default=None)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--noise", type=float, default=DEMO_NOISE_STD)
    parser.add_argument("--weights", type=Path, default=None, help="a candidate instead of the shipped expert")
    args = parser.parse_args()
    expert = (
        load_expert(args.weights, args.domain, args.noise)
        if args.weights
        else get_locomotion_expert(args.domain, args.noise)
    )
    spec = get_domain(args.domain)
    kinds: Counter[str] = Counter()
    for task in args.task or list(spec.tasks):
        env = spec.make(task)
        ant = env.unwrapped
        for i in range(args.episodes):
            rng = np.random.default_rng(EVAL_SEED + i)  # as evaluate_expert draws it
            env.reset(seed=EVAL_SEED + i)
            while True:
                _, _, terminated, truncated, info = env.step(expert.act(ant, rng))
                if terminated or truncated:
                    break
            if info["is_success"]:
                continue
            z = float(ant.data.qpos[2])
            kind = "timeout" if not info["fallen"] else "above" if z > 1.0 else "below" if z < 0.2 else "flip"
            kinds[kind] += 1
            print(
                f"{task} episode {i}: {kind} at step {ant._elapsed_steps}, z {z:.2f}, "
                f"{info['distance']:.2f} m from the goal"
            )
        env.close()
    print(dict(kinds))


if __name__ == "__main__":
    main()
