"""Every seed the benchmark uses, in one table, and the one seeding path for python, numpy, torch.

Two kinds of seed:

* **Episode seeds** reset an env (``env.reset(seed=...)``) and, where the policy is noisy, seed its
  noise. Each use has its own band of integers: ``base + RUN_STRIDE * run_seed + i`` for the i-th
  episode of a protocol run with seed ``run_seed``, ``base + i`` for the experts' and the
  references' fixed episodes. ``tests/test_seeding.py`` checks which bands are disjoint.
* **Salts** tell apart the random streams one run seed drives: ``stream(seed, SALT)`` is
  ``np.random.default_rng([seed, SALT])``, so the method's fit, the proxy selection, the inverse
  model and behavioural cloning never draw from each other's streams.

Every number below is what the shipped datasets, references, weights and results were made with:
changing one changes shipped numbers and is a protocol version bump (docs/specification.md §7).
"""

from __future__ import annotations

import hashlib
import random

import numpy as np

# -- episode seeds ---------------------------------------------------------------------------------
RUN_STRIDE = 10_000  # room for each run seed's episodes inside one band

REFERENCE_SEED = 1_000_000  # reference returns (random policy, noisy expert): 1e6 + i
EXPERT_EVALUATION_SEED = 2_000_000  # an expert's success bar (`xdio-bench experts evaluate`): 2e6 + i
# PPO candidates are ranked on other episodes than the bar's, so that the reported bar is not
# biased by the selection (a candidate picked on the bar's own episodes looks a few points better).
EXPERT_SELECTION_SEED = 3_000_000  # 3e6 + i
# BCO's evaluation of a run with seed s: 3e6 + 10 000 s + i. For s = 0 these are the selection's
# episodes of the same start states, in the agent domain; why that is harmless and why it stays:
# docs/specification.md §7.
BCO_EVALUATION_SEED = 3_000_000
BCO_EXPLORATION_SEED = 4_000_000  # BCO's random exploration, run seed s: 4e6 + 10 000 s + i
BCO_ALPHA_OFFSET = 5_000  # BCO(α) round r's episodes: exploration band + 5 000 + 100 r + i
BCO_ALPHA_ROUND_STRIDE = 100
EXPERT_TRAINING_STRIDE = 1_000  # PPO training env `rank` of training seed s: 1 000 s + rank

# -- salts of the per-run streams ------------------------------------------------------------------
SALT_PROXY_SELECTION = 0x5EED  # which proxy tasks (M) and inference demos (K) a run sees
SALT_ANONYMOUS_ORDER = 0xA7  # the anonymous protocol's order of each domain's body dims
SALT_INVERSE_MODEL = 0x1D  # the inverse dynamics model's weights and minibatches
SALT_BEHAVIOURAL_CLONING = 0xBC0  # behavioural cloning's weights and minibatches
SALT_BCO_ALPHA_NOISE = 0xA1FA  # BCO(α)'s action noise (with the round: [seed, round, salt])
# reference methods and baselines: their own stream, whatever else drew from the run seed
SALT_RANDOM_MAP = 0xBAD  # the `random` reference's mixing matrix
SALT_XDIO = 0xD10  # xDIO's minibatches
SALT_CCA = 0xCCA  # CCA's time pairing
SALT_INVARIANT_FEATURES = 0x1F  # IF's pairing and minibatches
SALT_GW = 0x6E0  # gw's trajectory pairs and its map's regression
SALT_TCC = 0x7CC  # tcc's encoders, frame samples and its map's regression
SALT_GROUND_TRUTH_FIT = 0xA11  # the legs' ceiling: its regression on hidden time-aligned pairs
SALT_TOLERANCE_NOISE = 0x70E  # `xdio-bench diagnose`: the noise its noise-F distortions add

SALTS: dict[str, int] = {name: value for name, value in globals().items() if name.startswith("SALT_")}


def stream(seed: int, salt: int) -> np.random.Generator:
    """The generator of one salted stream of ``seed``: ``default_rng([seed, salt])``."""
    return np.random.default_rng([seed, salt])


def reference_seeds(n_episodes: int) -> range:
    return range(REFERENCE_SEED, REFERENCE_SEED + n_episodes)


def expert_evaluation_seeds(n_episodes: int, base: int = EXPERT_EVALUATION_SEED) -> range:
    """An expert's episodes: ``base + i`` (``EXPERT_SELECTION_SEED`` to rank candidates)."""
    return range(base, base + n_episodes)


def bco_evaluation_seeds(run_seed: int, n_episodes: int) -> range:
    start = BCO_EVALUATION_SEED + RUN_STRIDE * run_seed
    return range(start, start + n_episodes)


def bco_exploration_seed(run_seed: int, episode: int) -> int:
    return BCO_EXPLORATION_SEED + RUN_STRIDE * run_seed + episode


def bco_alpha_seed(run_seed: int, round_: int, episode: int) -> int:
    return bco_exploration_seed(run_seed, BCO_ALPHA_OFFSET + BCO_ALPHA_ROUND_STRIDE * round_ + episode)


def dataset_seed(domain: str, task: str) -> int:
    """The generator seed of one dataset file, from its name: no two files share episodes."""
    return int.from_bytes(hashlib.sha256(f"xdio-v0/{domain}/{task}".encode()).digest()[:4], "little")


def seed_everything(seed: int) -> np.random.Generator:
    """Seed python's, numpy's and torch's global generators; return a numpy Generator.

    Torch and the BLAS under numpy run single-threaded: the protocol's networks and matrices are
    small, and one thread removes reduction-order differences. A method's linear algebra (CCA's)
    computed on 2 BLAS threads differs in its last bits, which HalfCheetah's dynamics amplify into
    other returns; the shipped sweeps ran on one thread (`experiments.executor.THREAD_VARS`).
    """
    import torch
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)

    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    return np.random.default_rng(seed)


def host() -> dict[str, str | None]:
    """What, besides the code, decides a run's last bits, recorded in every run: torch's CPU
    capability, the CPU's vendor and model, the BLAS kernel family numpy/scipy's OpenBLAS picked for this
    CPU, the machine, and the versions of the numeric libraries (docs/specification.md §6)."""
    import platform

    import mujoco
    import numpy
    import scipy.linalg  # noqa: F401  (loads scipy's own OpenBLAS, so the record never depends on import order)
    import torch
    from threadpoolctl import threadpool_info

    blas = sorted(
        {
            f"{i['internal_api']} {i.get('version') or '?'} {i.get('architecture') or '?'}"
            for i in threadpool_info()
            if i.get("user_api") == "blas"
        }
    )
    vendor, model = cpu_identity()
    return {
        "cpu_capability": cpu_capability(),
        "cpu_vendor": vendor,
        "cpu_model": model,
        "blas": "; ".join(blas) or None,
        "machine": platform.machine(),
        "torch": torch.__version__,
        "numpy": numpy.__version__,
        "mujoco": mujoco.__version__,
    }


def cpu_capability() -> str:
    """The vector unit torch picks its float kernels by (e.g. ``AVX2``): runs agree bit for bit
    only between hosts of one capability (docs/specification.md §6)."""
    import torch

    return torch.backends.cpu.get_cpu_capability()


def cpu_identity() -> tuple[str | None, str | None]:
    """The CPU's maker and model as the CPU names them (``AuthenticAMD``, ``AMD EPYC``; None
    where the system does not say). Torch's BLAS on x86 is MKL, which picks its kernels by
    vendor and processor generation as well as by vector unit, so two hosts of one torch
    capability may compute differently (measured: docs/specification.md §6)."""
    fields: dict[str, str] = {}
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as info:
            for line in info:
                key, _, value = line.partition(":")
                key = key.strip()
                if key in ("vendor_id", "CPU implementer", "model name", "CPU part") and key not in fields:
                    fields[key] = value.strip()
                if not line.strip() and fields:
                    break  # the first processor's block is enough
    except OSError:
        pass
    import platform

    vendor = fields.get("vendor_id") or fields.get("CPU implementer") or platform.processor() or None
    model = fields.get("model name") or fields.get("CPU part") or None
    # the lengths a results file's schema admits (leaderboard/schema.py, Host)
    return (vendor[:40] if vendor else None), (model[:120] if model else None)


def host_label(host: dict | None) -> str:
    """A host's kind in a few words: ``AVX512 AuthenticAMD (AMD EPYC)``, ``AVX2 (vendor not recorded)``."""
    if not host or not host.get("cpu_capability"):
        return "a host not recorded"
    model = f" ({host['cpu_model']})" if host.get("cpu_model") else ""
    return f"{host['cpu_capability']} {host.get('cpu_vendor') or '(vendor not recorded)'}{model}"
