"""The benchmark's own entries, in one table: each one's name, where its class lives, what kind of
entry it is and which tracks it runs in (docs/leaderboard.md says what the board does with each kind).

The board, the report, the CLI's help, the suites and the tests read this table; ``methods.py``
resolves a name through it. A method from outside the repository is not here: it is named on the
command line as ``package.module:Class`` or an entry point, and is always a method the board ranks.

Kinds:

* ``learning-free``: a map that learns nothing (the headroom rule's references, ``random`` the floor);
* ``ceiling``: the privileged exact map (reads both domains' physics): the headroom rule's top;
* ``oracle``: handed the agent's hidden demos (``self-demo``): never ranked;
* ``paper``: the paper's method and its baselines; ``later``: the methods that came after it;
* ``ablation``: the paper's method with one part taken out.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Kind = Literal["learning-free", "ceiling", "oracle", "paper", "later", "ablation"]
Track = Literal["anonymous", "named"]
BOTH: tuple[Track, ...] = ("anonymous", "named")
NAMED: tuple[Track, ...] = ("named",)


@dataclass(frozen=True)
class EntrySpec:
    """A reference entry: ``name`` is its method name (its results file, its board row)."""

    name: str
    target: str  # "module:Class"
    kind: Kind
    # The protocols it can run in: a map that reads state names, their documented meaning or the
    # task id runs in the named one only (docs/specification.md §5).
    tracks: tuple[Track, ...] = BOTH


# The order is the board's and the help's: within a kind, the order the tables list them in.
ENTRIES: tuple[EntrySpec, ...] = (
    EntrySpec("identity", "xdio_bench.references:Identity", "learning-free"),
    EntrySpec("moment-matching", "xdio_bench.references:MomentMatching", "learning-free"),
    EntrySpec("shared-parts", "xdio_bench.references:SharedParts", "learning-free", NAMED),
    EntrySpec("proxy-replay", "xdio_bench.references:ProxyReplay", "learning-free", NAMED),
    EntrySpec("joint-reading", "xdio_bench.references:JointReading", "learning-free", NAMED),
    EntrySpec("keypoint-geometry", "xdio_bench.references:KeypointGeometry", "learning-free", NAMED),
    EntrySpec("keypoint-angles", "xdio_bench.references:KeypointAngles", "learning-free", NAMED),
    EntrySpec("random", "xdio_bench.references:RandomLinear", "learning-free"),
    EntrySpec("self-demo", "xdio_bench.references:SelfDemo", "oracle", NAMED),
    EntrySpec("ground-truth", "xdio_bench.evaluation.ceilings:GroundTruthMap", "ceiling", NAMED),
    EntrySpec("xdio", "xdio_baselines.xdio:XDIO", "paper"),
    EntrySpec("cca", "xdio_baselines.cca:CCA", "paper"),
    EntrySpec("if", "xdio_baselines.invariant_features:InvariantFeatures", "paper"),
    EntrySpec("cyclegan", "xdio_baselines.cyclegan:CycleGAN", "paper"),
    EntrySpec("gw", "xdio_baselines.gw:GW", "later"),
    EntrySpec("tcc", "xdio_baselines.tcc:TCC", "later"),
    EntrySpec("xdio-no-adaptation", "xdio_baselines.xdio_ablations:XDIOWithoutAdaptation", "ablation"),
    EntrySpec("xdio-no-mi", "xdio_baselines.xdio_ablations:XDIOWithoutMI", "ablation"),
    EntrySpec("xdio-no-temporal", "xdio_baselines.xdio_ablations:XDIOWithoutTemporal", "ablation"),
)
BY_NAME: dict[str, EntrySpec] = {e.name: e for e in ENTRIES}


def names(*kinds: Kind, track: Track | None = None) -> tuple[str, ...]:
    """The entries of ``kinds`` (every kind if none), in table order; ``track``: only those that
    run in that protocol."""
    return tuple(e.name for e in ENTRIES if (not kinds or e.kind in kinds) and (track is None or track in e.tracks))


# Derived facts the board and the headroom rule read (docs/headroom.md).
LEARNING_FREE: dict[str, tuple[str, ...]] = {t: names("learning-free", track=t) for t in BOTH}
CEILING = names("ceiling")[0]
PAPER_METHODS = names("paper")
METHODS_HELP = (
    "reference name ("
    + ", ".join(names("oracle", "learning-free", "paper", "later", "ablation"))
    + "), package.module:Class, or an entry point of group xdio_bench.methods"
)
