"""xDIO with four times the training budget (8000 outer steps instead of 2000), for the
locomotion question "would a longer fit close the gap?" (docs/results.md). Not a leaderboard
entry: an experiment, run (for docs/measurements/xdio-8000-steps-T.json, T = M-A2A, M-A2C) as

    PYTHONPATH=scripts xdio-bench eval xdio_budget:XDIOLong --task T --seeds 1 \
        --out docs/measurements/xdio-8000-steps-T.json
"""

from __future__ import annotations

from dataclasses import dataclass

from xdio_baselines.xdio import XDIO, XDIOConfig


@dataclass
class XDIOLongConfig(XDIOConfig):
    steps: int = 8000


class XDIOLong(XDIO):
    name = "xdio-8000-steps"
    config_class = XDIOLongConfig
