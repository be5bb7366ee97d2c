"""A test method whose first fit kills its own process with SIGKILL (a worker dying mid-run):
the marker file named by XDIO_TEST_KILL_MARKER records that it did; later fits succeed."""

from __future__ import annotations

import os
import signal
from pathlib import Path


class KillOnce:
    name = "kill-once"

    def fit(self, problem, *, seed: int):
        marker = Path(os.environ["XDIO_TEST_KILL_MARKER"])
        if not marker.exists():
            marker.write_text(f"{os.getpid()}\n")
            os.kill(os.getpid(), signal.SIGKILL)
        return lambda body_states: body_states  # D-R2R: the same body on both sides
