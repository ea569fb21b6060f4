"""The single weighted QP (thesis Sec. 4.3, (4.29)–(4.31)), built apart from its solvers.

The task errors Δd_i = D_i u − d_i,des (4.29) give the cost G = ½ uᵀ H u − fᵀ u with
H = Σ D_iᵀ W_i D_i + W_reg and f = Σ D_iᵀ W_i d_i,des (4.30), where the regularization
task (4.28), u_des = 0 with D = I, contributes its diagonal weights W_reg; the constraints
are box bounds on τ_act and 0 ≤ ρ ≤ ρ_max (4.31), plus optional general rows l ≤ A u ≤ h
(joint position and velocity limits through the constraint attractors of Sec. 3.3, which
the thesis left as future work). The backends that solve it are looked up by name in
:mod:`footfall.wbc.solvers`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from footfall import _core
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.wbc.tasks.base import TaskRows


class QpProblem(NamedTuple):
    """min ½ uᵀHu − fᵀu  s.t.  lower ≤ u ≤ upper,  a_lower ≤ A u ≤ a_upper."""

    H: FloatArray
    f: FloatArray
    lower: FloatArray
    upper: FloatArray
    A: FloatArray
    a_lower: FloatArray
    a_upper: FloatArray


def assemble(
    tasks: list[TaskRows],
    regularization: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    A: FloatArray | None = None,
    a_lower: FloatArray | None = None,
    a_upper: FloatArray | None = None,
) -> QpProblem:
    """Return the QP of (4.30)–(4.31) for the tasks, regularization weights and bounds.

    H and f are summed task by task in :mod:`footfall._core`.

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
    H, f = _core.assemble(
        [task.D for task in tasks],
        [task.d for task in tasks],
        [task.weights for task in tasks],
        regularization,
    )
    if A is None or a_lower is None or a_upper is None:
        return QpProblem(H, f, lower, upper, np.zeros((0, n)), np.zeros(0), np.zeros(0))
    return QpProblem(H, f, lower, upper, A, a_lower, a_upper)
