"""Shared fixtures: every registered id, and a temporary data root."""

from __future__ import annotations

import shutil

import pytest
import torch

from xdio_bench.data.store import DATA_ENV_VAR, SHIPPED_ROOT
from xdio_bench.tasks import DOMAINS, TASKS

# The protocol runs torch single-threaded (xdio_bench.seeding); so do the tests, which would
# otherwise oversubscribe the two cores of the reference machine.
torch.set_num_threads(1)


def all_env_configs() -> list[tuple[str, dict]]:
    """Every (domain, domain task) pair once, and every registered id at least once: each domain
    id at its default task, each cross-domain id on the pairs it is the first to reach (or, if it
    reaches none, on its first inference split), and the pairs no task uses through the domain id."""
    configs: list[tuple[str, dict]] = []
    seen: set[tuple[str, str]] = set()
    for domain in DOMAINS.values():
        configs.append((domain.env_id, {}))
        seen.add((domain.name, next(iter(domain.tasks))))
    for task in TASKS.values():
        reached = []
        for role in ("agent", "expert"):
            for split in task.splits:
                pair = (task.domain(role).name, task.domain_task(split))
                if pair not in seen:
                    seen.add(pair)
                    reached.append({"domain": role, "task": split})
        configs += [(task.env_id, kw) for kw in reached or [{"domain": "agent", "task": task.inference_splits[0]}]]
    for domain in DOMAINS.values():
        configs += [(domain.env_id, {"task": t}) for t in domain.tasks if (domain.name, t) not in seen]
    return configs


def config_id(config: tuple[str, dict]) -> str:
    env_id, kwargs = config
    return "-".join([env_id.split("/")[1], *kwargs.values()])


@pytest.fixture
def tmp_data_root(tmp_path, monkeypatch):
    """A private copy of the shipped datasets, selected through the data-root variable."""
    root = tmp_path / "data"
    shutil.copytree(SHIPPED_ROOT, root)
    monkeypatch.setenv(DATA_ENV_VAR, str(root))
    return root
