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
file in this package with a :class:`QpSolver` subclass: every module here is imported and
each subclass answers to its :meth:`~QpSolver.registry_names`.
"""

from __future__ import annotations

import importlib
import pkgutil

from footfall.errors import SolverNotFoundError
from footfall.wbc.solvers.base import QpSolution, QpSolver, SolveStatus
from footfall.wbc.solvers.daqp import DaqpSolver
from footfall.wbc.solvers.proxqp import ProxqpSolver
from footfall.wbc.solvers.qpsolvers_backend import QpsolversSolver


def _backends() -> tuple[type[QpSolver], ...]:
    """Return the backends: the QpSolver subclasses of this package's modules, by module."""
    for module in pkgutil.iter_modules(__path__):
        importlib.import_module(f"{__name__}.{module.name}")
    return tuple(sorted(QpSolver.__subclasses__(), key=lambda cls: cls.__module__))


def available_solvers() -> tuple[str, ...]:
    """Return the names :func:`get_solver` accepts here."""
    return tuple(name for backend in _backends() for name in backend.registry_names())


def get_solver(name: str) -> QpSolver:
    """Return a new backend for registry ``name`` (see the module docstring).

    Raises
    ------
    SolverNotFoundError
        No backend of that name is registered or installed; the message lists those that are.
    """
    for backend in _backends():
        if name in backend.registry_names():
            return backend.from_name(name)
    known = ", ".join(available_solvers())
    raise SolverNotFoundError(f"unknown QP solver {name!r}; known: {known}")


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
