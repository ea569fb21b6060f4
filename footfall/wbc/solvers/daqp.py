"""DAQP (a dual active-set solver), warm-started: registry name ``"daqp"``, the default.

One workspace (``daqp.Model``) is kept and its data replaced each tick while the problem's
dimensions stay the same, so the active set carries over: one iteration instead of about
ten, and 20–40 % off the solve (walking Talos, G1). A change of dimensions (one foot to
two, or back) starts it cold; a switch from one foot to the other keeps them, and the
previous active set is then only a poorer start, which the solver corrects.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.wbc.qp import QpProblem
from footfall.wbc.solvers.base import QpSolver, SolveStatus


class DaqpSolver(QpSolver):
    """DAQP with one reused, warm-started workspace."""

    name = "daqp"

    def __init__(self) -> None:
        self._model: Any = None
        self._shape: tuple[int, int] | None = None

    def reset(self) -> None:
        """Drop the workspace."""
        self._model = None

    def _solve(self, p: QpProblem) -> FloatArray | tuple[SolveStatus, str]:
        import daqp

        H = np.ascontiguousarray(p.H)
        f = np.ascontiguousarray(-p.f)
        A = np.ascontiguousarray(p.A)
        upper = np.concatenate((p.upper, p.a_upper))
        lower = np.concatenate((p.lower, p.a_lower))
        shape = (H.shape[0], A.shape[0])
        if self._model is None or self._shape != shape:
            model = daqp.Model()  # keeps its own references to the arrays it is given
            exitflag, _ = model.setup(H, f, A, upper, lower)
            self._model, self._shape = model, shape
            stage = "setup"
        else:
            exitflag = self._model.update(H=H, f=f, A=A, bupper=upper, blower=lower)
            stage = "update"
        if exitflag < 0:
            return SolveStatus.FAILED, f"DAQP {stage} exit flag {exitflag}"
        x, _, exitflag, _ = self._model.solve()
        if exitflag < 1:
            return SolveStatus.FAILED, f"DAQP exit flag {exitflag}"
        return np.array(x, dtype=np.float64)
