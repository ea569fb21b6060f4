"""The single weighted QP (thesis Sec. 4.3, (4.29)–(4.31)) and its solvers.

The task errors Δd_i = D_i u − d_i,des (4.29) give the cost G = ½ uᵀ H u − fᵀ u with
H = Σ D_iᵀ W_i D_i and f = Σ D_iᵀ W_i d_i,des (4.30); the constraints are box bounds on
τ_act and 0 ≤ ρ ≤ ρ_max (4.31), plus optional general rows l ≤ A u ≤ h (joint position and
velocity limits through the constraint attractors of Sec. 3.3, which the thesis left as
future work). Solvers: DAQP (default) and ProxQP.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.wbc.tasks import Task


class QpProblem(NamedTuple):
    """min ½ uᵀHu − fᵀu  s.t.  lower ≤ u ≤ upper,  a_lower ≤ A u ≤ a_upper."""

    H: FloatArray
    f: FloatArray
    lower: FloatArray
    upper: FloatArray
    A: FloatArray
    a_lower: FloatArray
    a_upper: FloatArray


@dataclass(frozen=True)
class QpSolution:
    """Result of one QP solve.

    Attributes
    ----------
    u
        Optimal inputs, or None when the solver failed.
    solve_time
        Wall time of the solver call [s].
    status
        "optimal" or a message saying why not.
    """

    u: FloatArray | None
    solve_time: float
    status: str


def assemble(
    tasks: list[Task],
    lower: FloatArray,
    upper: FloatArray,
    A: FloatArray | None = None,
    a_lower: FloatArray | None = None,
    a_upper: FloatArray | None = None,
) -> QpProblem:
    """Return the QP of (4.30)–(4.31) for the tasks and bounds."""
    n = lower.size
    H = np.zeros((n, n))
    f = np.zeros(n)
    for task in tasks:
        WD = task.weights[:, None] * task.D
        H += task.D.T @ WD
        f += WD.T @ task.d
    if A is None or a_lower is None or a_upper is None:
        return QpProblem(H, f, lower, upper, np.zeros((0, n)), np.zeros(0), np.zeros(0))
    return QpProblem(H, f, lower, upper, A, a_lower, a_upper)


class QpSolver:
    """A QP backend: ``"daqp"`` or ``"proxqp"``."""

    def __init__(self, backend: str = "daqp") -> None:
        if backend not in ("daqp", "proxqp"):
            raise InvalidInputError(f"unknown QP backend {backend!r}; use 'daqp' or 'proxqp'")
        self.backend = backend

    def solve(self, problem: QpProblem) -> QpSolution:
        """Solve the problem; never raises for a numerical failure (see ``status``)."""
        start = time.perf_counter()
        try:
            u, status = self._daqp(problem) if self.backend == "daqp" else self._proxqp(problem)
        except (ValueError, ArithmeticError) as error:  # backend-level failure
            u, status = None, f"solver error: {error}"
        elapsed = time.perf_counter() - start
        if u is not None and not np.all(np.isfinite(u)):
            u, status = None, "solver returned non-finite values"
        return QpSolution(u, elapsed, status)

    def _daqp(self, p: QpProblem) -> tuple[FloatArray | None, str]:
        import daqp

        upper = np.ascontiguousarray(np.concatenate((p.upper, p.a_upper)))
        lower = np.ascontiguousarray(np.concatenate((p.lower, p.a_lower)))
        sense = np.zeros(upper.size, dtype=np.intc)  # DAQP may write into it: a fresh one
        x, _, exitflag, _ = daqp.solve(
            np.ascontiguousarray(p.H),
            np.ascontiguousarray(-p.f),
            np.ascontiguousarray(p.A),
            upper,
            lower,
            sense,
        )
        if exitflag < 1:
            return None, f"DAQP exit flag {exitflag}"
        return np.array(x, dtype=np.float64), "optimal"

    def _proxqp(self, p: QpProblem) -> tuple[FloatArray | None, str]:
        import qpsolvers

        solution = qpsolvers.solve_problem(
            qpsolvers.Problem(
                P=p.H,
                q=-p.f,
                G=np.vstack((p.A, -p.A)) if p.A.size else None,
                h=np.concatenate((p.a_upper, -p.a_lower)) if p.A.size else None,
                lb=p.lower,
                ub=p.upper,
            ),
            solver="proxqp",
        )
        if not solution.found:
            return None, "ProxQP found no solution"
        return np.asarray(solution.x, dtype=np.float64), "optimal"
