"""The single weighted QP (thesis Sec. 4.3, (4.29)–(4.31)) and its solvers.

The task errors Δd_i = D_i u − d_i,des (4.29) give the cost G = ½ uᵀ H u − fᵀ u with
H = Σ D_iᵀ W_i D_i + W_reg and f = Σ D_iᵀ W_i d_i,des (4.30), where the regularization
task (4.28), u_des = 0 with D = I, contributes its diagonal weights W_reg; the constraints
are box bounds on τ_act and 0 ≤ ρ ≤ ρ_max (4.31), plus optional general rows l ≤ A u ≤ h
(joint position and velocity limits through the constraint attractors of Sec. 3.3, which
the thesis left as future work). Solvers: DAQP (default) and ProxQP.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, NamedTuple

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
    regularization: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    A: FloatArray | None = None,
    a_lower: FloatArray | None = None,
    a_upper: FloatArray | None = None,
) -> QpProblem:
    """Return the QP of (4.30)–(4.31) for the tasks, regularization weights and bounds.

    Raises
    ------
    InvalidInputError
        No task, or regularization weights that are not positive (H must be positive
        definite).
    """
    if not tasks:
        raise InvalidInputError("a QP needs at least one task")
    n = lower.size
    if regularization.shape != (n,) or not np.all(regularization > 0.0):
        raise InvalidInputError(f"regularization needs {n} positive weights (4.28)")
    D = np.vstack([task.D for task in tasks])  # all tasks stacked: H = Dᵀ W D, f = Dᵀ W d
    WD = np.concatenate([task.weights for task in tasks])[:, None] * D
    H = D.T @ WD
    H.flat[:: n + 1] += regularization  # (4.28): W_reg on the diagonal
    f = WD.T @ np.concatenate([task.d for task in tasks])
    if A is None or a_lower is None or a_upper is None:
        return QpProblem(H, f, lower, upper, np.zeros((0, n)), np.zeros(0), np.zeros(0))
    return QpProblem(H, f, lower, upper, A, a_lower, a_upper)


class QpSolver:
    """A QP backend: ``"daqp"`` (default) or ``"proxqp"``.

    Both are warm-started from the previous tick while the problem's dimensions stay the
    same; a change of dimensions (one foot to two, or back) starts the solver cold. A
    switch from one foot to the other keeps them: the previous active set is then only a
    poorer start, which the solver corrects. DAQP keeps one
    workspace (``daqp.Model``) whose data are replaced each tick, so its active set carries
    over: one iteration instead of about ten, and 20–40 % off the solve (walking Talos, G1).
    ProxQP starts from the previous primal and dual solution.
    """

    def __init__(self, backend: str = "daqp", eps_abs: float = 1e-7) -> None:
        if backend not in ("daqp", "proxqp"):
            raise InvalidInputError(f"unknown QP backend {backend!r}; use 'daqp' or 'proxqp'")
        self.backend = backend
        self.eps_abs = eps_abs
        self._daqp_model: Any = None
        self._daqp_shape: tuple[int, int] | None = None
        self._proxqp_solver: Any = None

    def solve(self, problem: QpProblem) -> QpSolution:
        """Solve the problem; never raises for a numerical failure (see ``status``)."""
        start = time.perf_counter()
        try:
            u, status = self._daqp(problem) if self.backend == "daqp" else self._proxqp(problem)
        except (ValueError, ArithmeticError, RuntimeError) as error:  # backend-level failure
            u, status = None, f"solver error: {error}"
        elapsed = time.perf_counter() - start
        if u is not None and not np.all(np.isfinite(u)):
            u, status = None, "solver returned non-finite values"
        if u is None:  # the next solve starts cold
            self._daqp_model = self._proxqp_solver = None
        return QpSolution(u, elapsed, status)

    def _daqp(self, p: QpProblem) -> tuple[FloatArray | None, str]:
        import daqp

        H = np.ascontiguousarray(p.H)
        f = np.ascontiguousarray(-p.f)
        A = np.ascontiguousarray(p.A)
        upper = np.concatenate((p.upper, p.a_upper))
        lower = np.concatenate((p.lower, p.a_lower))
        shape = (H.shape[0], A.shape[0])
        if self._daqp_model is None or self._daqp_shape != shape:
            model = daqp.Model()  # keeps its own references to the arrays it is given
            exitflag, _ = model.setup(H, f, A, upper, lower)
            self._daqp_model, self._daqp_shape = model, shape
            stage = "setup"
        else:
            exitflag = self._daqp_model.update(H=H, f=f, A=A, bupper=upper, blower=lower)
            stage = "update"
        if exitflag < 0:
            return None, f"DAQP {stage} exit flag {exitflag}"
        x, _, exitflag, _ = self._daqp_model.solve()
        if exitflag < 1:
            return None, f"DAQP exit flag {exitflag}"
        return np.array(x, dtype=np.float64), "optimal"

    def _proxqp(self, p: QpProblem) -> tuple[FloatArray | None, str]:
        from proxsuite import proxqp

        n, n_in = p.H.shape[0], p.A.shape[0]
        qp = self._proxqp_solver
        if qp is None or (qp.model.dim, qp.model.n_in) != (n, n_in):
            qp = proxqp.dense.QP(n, 0, n_in, True)
            qp.settings.eps_abs = self.eps_abs
            qp.settings.eps_rel = 0.0
            qp.init(p.H, -p.f, None, None, p.A, p.a_lower, p.a_upper, p.lower, p.upper)
            qp.solve()  # cold: a warm start before any result crashes ProxQP 0.8
            qp.settings.initial_guess = proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            self._proxqp_solver = qp
        else:
            qp.update(p.H, -p.f, None, None, p.A, p.a_lower, p.a_upper, p.lower, p.upper)
            qp.solve()
        if qp.results.info.status != proxqp.QPSolverOutput.PROXQP_SOLVED:
            return None, f"ProxQP status {qp.results.info.status.name}"
        return np.array(qp.results.x, dtype=np.float64), "optimal"
