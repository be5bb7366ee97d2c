"""What a method's ``fit`` may reach besides its problem: nothing of the benchmark's own data.

While a method fits (``evaluation.protocol.fit_map``), the package's public loaders of dataset
files and reference returns are *sealed*, and in the anonymous protocol the task table's lookup
too: a method that calls them gets a one-line :class:`SealedError`, and its run is recorded as
failed. Everything a method may use is in its ``AlignmentProblem``. This closes the easy doors
only: code can still import the package's internals or read the files from disk (the residual
risks, docs/specification.md §5).
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator

# What is sealed now: "data" (dataset files and references) or "data+tasks" (and the task table).
_SEALED: contextvars.ContextVar[tuple[str, str] | None] = contextvars.ContextVar("xdio_sealed", default=None)


class SealedError(RuntimeError):
    """A method reached, from inside ``fit``, for something the protocol does not hand it."""


@contextlib.contextmanager
def sealed(method: str, *, tasks: bool) -> Iterator[None]:
    """Seal the dataset loaders (and, with ``tasks``, the task lookup) while ``method`` fits."""
    token = _SEALED.set((method, "data+tasks" if tasks else "data"))
    try:
        yield
    finally:
        _SEALED.reset(token)


def check_unsealed(what: str, *, task_lookup: bool = False) -> None:
    """Raise SealedError if a method is fitting and ``what`` is sealed for it."""
    state = _SEALED.get()
    if state is None or (task_lookup and state[1] != "data+tasks"):
        return
    raise SealedError(
        f"{state[0]} read {what} from inside fit: the protocol hands a method its "
        "AlignmentProblem and nothing else (docs/specification.md §5)"
    )
