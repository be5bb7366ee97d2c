"""The import direction of docs/architecture.md, enforced: every module's imports (module-level
and lazy ones inside functions alike) point down the layers, and the import graph has no cycle."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = {"xdio_bench": ROOT / "xdio_bench", "xdio_baselines": ROOT / "baselines"}

# Lowest first; a module may import its own layer and the layers below it, never above.
LAYERS: list[tuple[str, tuple[str, ...]]] = [
    (
        "foundation",
        (
            "xdio_bench._io",
            "xdio_bench.seeding",
            "xdio_bench.rollout",
            "xdio_bench.families",
            "xdio_bench.entries",
            "xdio_bench.regression",
            "xdio_bench.paths",
            "xdio_bench.sealing",
        ),
    ),
    ("envs", ("xdio_bench.envs",)),
    ("tasks", ("xdio_bench.tasks", "xdio_bench")),
    ("experts and methods", ("xdio_bench.experts", "xdio_bench.methods", "xdio_bench.references", "xdio_bench.pace")),
    ("baselines", ("xdio_baselines",)),
    ("data", ("xdio_bench.data",)),
    ("evaluation", ("xdio_bench.evaluation",)),
    ("consumers", ("xdio_bench.leaderboard", "xdio_bench.experiments", "xdio_bench.render")),
    (
        "cli",
        (
            "xdio_bench.cli",
            "xdio_bench.cli_base",
            "xdio_bench.cli_board",
            "xdio_bench.cli_data",
            "xdio_bench.cli_experiments",
        ),
    ),
]


def module_name(package: str, root: Path, path: Path) -> str:
    parts = [package, *path.relative_to(root).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES: dict[str, Path] = {module_name(pkg, root, p): p for pkg, root in PACKAGES.items() for p in root.rglob("*.py")}


def resolve(name: str) -> str | None:
    """The package module ``name`` is, or lies in (``xdio_bench.experts.locomotion.features`` ->
    ``xdio_bench.experts.locomotion``); None outside the packages."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def imports_of(module: str) -> set[str]:
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([node.module] if node.module else []))
            # `from pkg import mod` imports the module pkg.mod; `from mod import name` imports mod
            names = [f"{base}.{alias.name}" for alias in node.names]
        else:
            continue
        for name in names:
            target = resolve(name)
            if target and target != module:
                found.add(target)
    return found


GRAPH = {m: imports_of(m) for m in MODULES}


def layer_of(module: str) -> int:
    best = None
    for index, (_, prefixes) in enumerate(LAYERS):
        for prefix in prefixes:
            if module == prefix or module.startswith(prefix + "."):
                if best is None or len(prefix) > best[1]:
                    best = (index, len(prefix))
    assert best is not None, f"{module} is in no layer of docs/architecture.md"
    return best[0]


def test_every_module_is_in_a_layer():
    for module in MODULES:
        layer_of(module)


def test_imports_point_down_the_layers():
    upward = [
        f"{m} ({LAYERS[layer_of(m)][0]}) imports {t} ({LAYERS[layer_of(t)][0]})"
        for m, targets in GRAPH.items()
        for t in targets
        if layer_of(t) > layer_of(m)
    ]
    assert not upward, "\n".join(sorted(upward))


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of ``graph`` as a path that returns to its start, or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return path[path.index(nxt) :] + [nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def test_the_import_graph_has_no_cycle():
    cycle = find_cycle(GRAPH)
    assert cycle is None, " -> ".join(cycle)


def test_the_cycle_finder_finds_one():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set(), "c": {"a"}}) is None


def test_the_graph_sees_lazy_and_relative_imports():
    assert "xdio_bench.experts.locomotion" in GRAPH["xdio_bench.experts"]  # inside get_expert
    assert "xdio_bench.cli_experiments" in GRAPH["xdio_bench.cli"]


@pytest.mark.parametrize(
    "module, forbidden",
    [
        ("xdio_bench.envs.reacher", ("xdio_bench.experts", "xdio_bench.evaluation", "xdio_bench.cli")),
        ("xdio_bench.envs.ant", ("xdio_bench.experts", "xdio_bench.evaluation", "xdio_bench.cli")),
        ("xdio_bench.envs.halfcheetah", ("xdio_bench.experts", "xdio_bench.evaluation", "xdio_bench.cli")),
        ("xdio_bench.evaluation.protocol", ("xdio_bench.cli", "xdio_bench.leaderboard", "xdio_bench.experiments")),
    ],
)
def test_importing_a_layer_loads_nothing_above_it(module, forbidden):
    """At run time too: importing the module (and running ``import xdio_bench``) loads none of them."""
    code = f"import sys, {module}; print(sorted(m for m in sys.modules if m.startswith({forbidden!r})))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "[]"


def test_tasks_name_their_envs_without_importing_them():
    """The task table names each domain's env class by a ``module:Class`` string: importing it
    builds no physics, and an env module never has to know the tasks it serves."""
    assert not {m for m in GRAPH["xdio_bench.tasks"] if m.startswith("xdio_bench.envs")}
