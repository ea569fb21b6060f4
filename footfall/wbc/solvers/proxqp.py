"""ProxQP (a proximal augmented-Lagrangian solver), warm-started: registry name ``"proxqp"``.

A dense ProxQP workspace is kept while the problem's dimensions stay the same and each
solve starts from the previous primal and dual solution; a change of dimensions starts it
cold. It stops at ``eps_abs`` on its KKT residuals (no relative tolerance).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.wbc.qp import QpProblem
from footfall.wbc.solvers.base import QpSolver, SolveStatus


class ProxqpSolver(QpSolver):
    """ProxQP, warm-started from its previous result.

    Parameters
    ----------
    eps_abs
        Absolute tolerance on the KKT residuals.
    """

    name = "proxqp"

    def __init__(self, eps_abs: float = 1e-7) -> None:
        self.eps_abs = eps_abs
        self._qp: Any = None

    def reset(self) -> None:
        """Drop the workspace."""
        self._qp = None

    def _solve(self, p: QpProblem) -> FloatArray | tuple[SolveStatus, str]:
        from proxsuite import proxqp

        n, n_in = p.H.shape[0], p.A.shape[0]
        qp = self._qp
        if qp is None or (qp.model.dim, qp.model.n_in) != (n, n_in):
            qp = proxqp.dense.QP(n, 0, n_in, True)
            qp.settings.eps_abs = self.eps_abs
            qp.settings.eps_rel = 0.0
            qp.init(p.H, -p.f, None, None, p.A, p.a_lower, p.a_upper, p.lower, p.upper)
            qp.solve()  # cold: a warm start before any result crashes ProxQP 0.8
            qp.settings.initial_guess = proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            self._qp = qp
        else:
            qp.update(p.H, -p.f, None, None, p.A, p.a_lower, p.a_upper, p.lower, p.upper)
            qp.solve()
        if qp.results.info.status != proxqp.QPSolverOutput.PROXQP_SOLVED:
            return SolveStatus.FAILED, f"ProxQP status {qp.results.info.status.name}"
        return np.array(qp.results.x, dtype=np.float64)
