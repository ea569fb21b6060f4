"""DAQP (a dual active-set solver), warm-started: registry name ``"daqp"``, the default.

DAQP's C solver is compiled into :mod:`footfall._core` (built from DAQP's source
distribution). One workspace is kept and its data replaced each tick while the problem's
dimensions stay the same, so the active set carries over: one iteration instead of about
ten, and 20–40 % off the solve (walking Talos, G1). A change of dimensions (one foot to
two, or back) starts it cold; a switch from one foot to the other keeps them, and the
previous active set is then only a poorer start, which the solver corrects.
"""

from __future__ import annotations

from footfall import _core
from footfall._typing import FloatArray
from footfall.wbc.qp import QpProblem
from footfall.wbc.solvers.base import QpSolution, QpSolver, SolveStatus


class DaqpSolver(QpSolver):
    """DAQP with one reused, warm-started workspace (:class:`footfall._core.DaqpWorkspace`)."""

    name = "daqp"

    def __init__(self) -> None:
        self._workspace = _core.DaqpWorkspace()

    def reset(self) -> None:
        """Drop the workspace."""
        self._workspace.reset()

    def solve_compiled(self, qp: _core.WholeBodyQp, joint_limits: bool) -> QpSolution:
        """Solve the compiled builder's QP in the core, with the same workspace as :meth:`solve`."""
        return self._timed(lambda: _outcome(qp.solve_daqp(self._workspace, joint_limits)))

    def _solve(self, p: QpProblem) -> FloatArray | tuple[SolveStatus, str]:
        return _outcome(
            self._workspace.solve(p.H, p.f, p.lower, p.upper, p.A, p.a_lower, p.a_upper)
        )


def _outcome(result: tuple[int, FloatArray, int, float]) -> FloatArray | tuple[SolveStatus, str]:
    """Return u of a workspace's solve, or its failure (DAQP's exit flag < 1)."""
    exitflag, u, _, _ = result
    if exitflag < 1:
        return SolveStatus.FAILED, f"DAQP exit flag {exitflag}"
    return u
