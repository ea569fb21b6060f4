"""Any solver of the ``qpsolvers`` package, cold each tick: registry names ``"qpsolvers:NAME"``.

``NAME`` is one of ``qpsolvers.available_solvers`` (those installed), e.g.
``"qpsolvers:quadprog"``. The plain fallback for trying a solver: no workspace is kept and
each problem is solved from scratch through ``qpsolvers.solve_problem``; the general rows
a_lower ≤ A u ≤ a_upper become G u ≤ h with G = [A; −A], h = [a_upper; −a_lower] (rows
with an infinite bound left out), the bounds ``lb``, ``ub``. Each solver runs at its own
default tolerances (ProxQP's through qpsolvers stops at eps_abs = 1e-3, about 1 % of the
torques of a standing QP); settings passed to :class:`QpsolversSolver` go to the solver.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.wbc.qp import QpProblem
from footfall.wbc.solvers.base import QpSolver, SolveStatus

PREFIX = "qpsolvers:"
"""Registry names of this backend: the prefix, then the qpsolvers solver name."""


def installed() -> tuple[str, ...]:
    """Return the registry names of the installed qpsolvers solvers (none without qpsolvers)."""
    try:
        import qpsolvers
    except ImportError:
        return ()
    return tuple(PREFIX + name for name in qpsolvers.available_solvers)


class QpsolversSolver(QpSolver):
    """One ``qpsolvers`` solver, cold each tick.

    Parameters
    ----------
    solver
        Its name in ``qpsolvers.available_solvers``.
    settings
        Keyword arguments for the solver (qpsolvers forwards them), e.g. ``eps_abs``.
    """

    def __init__(self, solver: str, **settings: Any) -> None:
        self.solver = solver
        self.name = PREFIX + solver
        self.settings = settings

    @classmethod
    def registry_names(cls) -> tuple[str, ...]:
        """Return ``"qpsolvers:NAME"`` for each installed solver."""
        return installed()

    @classmethod
    def from_name(cls, name: str) -> QpSolver:
        """Return the backend of ``"qpsolvers:NAME"`` at the solver's default settings."""
        return cls(name.removeprefix(PREFIX))

    def reset(self) -> None:
        """Nothing to forget: every solve is cold."""

    def _solve(self, p: QpProblem) -> FloatArray | tuple[SolveStatus, str]:
        import qpsolvers

        upper, lower = np.isfinite(p.a_upper), np.isfinite(p.a_lower)
        G = np.vstack((p.A[upper], -p.A[lower]))
        h = np.concatenate((p.a_upper[upper], -p.a_lower[lower]))
        problem = qpsolvers.Problem(p.H, -p.f, G, h, lb=p.lower, ub=p.upper)
        try:
            solution = qpsolvers.solve_problem(problem, self.solver, **self.settings)
        except qpsolvers.QPError as error:  # e.g. quadprog's "constraints are inconsistent"
            return SolveStatus.FAILED, f"{self.name}: {error}"
        if not solution.found or solution.x is None:
            return SolveStatus.FAILED, f"{self.name} found no solution"
        return np.asarray(solution.x, dtype=np.float64)
