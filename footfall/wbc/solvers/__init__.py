"""QP backends by name (thesis Sec. 4.3's QP, solved by a swappable solver).

======================  ===========================================================
name                    backend
======================  ===========================================================
``"daqp"``              :class:`DaqpSolver`, warm-started (the default)
``"proxqp"``            :class:`ProxqpSolver`, warm-started
``"qpsolvers:NAME"``    :class:`QpsolversSolver`: solver NAME of ``qpsolvers``, cold
======================  ===========================================================

:func:`get_solver` builds a fresh backend (each keeps its own warm start, so one per
controller); :func:`available_solvers` lists the names that work here. A new backend is one
file with a :class:`QpSolver` subclass and one line in ``_BACKENDS``: the part of a name
before ``":"`` picks the entry, the part after it is passed on.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

from footfall.errors import SolverNotFoundError
from footfall.wbc.solvers.base import QpSolution, QpSolver, SolveStatus
from footfall.wbc.solvers.daqp import DaqpSolver
from footfall.wbc.solvers.proxqp import ProxqpSolver
from footfall.wbc.solvers.qpsolvers_backend import QpsolversSolver, installed


class _Backend(NamedTuple):
    """A registry entry: how to build it from the name's part after ``":"``, and its names."""

    create: Callable[[str], QpSolver]
    names: Callable[[], tuple[str, ...]]


_BACKENDS = {
    "daqp": _Backend(lambda _: DaqpSolver(), lambda: ("daqp",)),
    "proxqp": _Backend(lambda _: ProxqpSolver(), lambda: ("proxqp",)),
    "qpsolvers": _Backend(QpsolversSolver, installed),
}
"""Backend families by the part of a name before ``":"``."""


def available_solvers() -> tuple[str, ...]:
    """Return the names :func:`get_solver` accepts here."""
    return tuple(name for backend in _BACKENDS.values() for name in backend.names())


def get_solver(name: str) -> QpSolver:
    """Return a new backend for registry ``name`` (see the module docstring).

    Raises
    ------
    SolverNotFoundError
        No backend of that name is registered or installed; the message lists those that are.
    """
    family, _, argument = name.partition(":")
    backend = _BACKENDS.get(family)
    if backend is None or name not in backend.names():
        known = ", ".join(available_solvers())
        raise SolverNotFoundError(f"unknown QP solver {name!r}; known: {known}")
    return backend.create(argument)


__all__ = [
    "DaqpSolver",
    "ProxqpSolver",
    "QpSolution",
    "QpSolver",
    "QpsolversSolver",
    "SolveStatus",
    "available_solvers",
    "get_solver",
]
