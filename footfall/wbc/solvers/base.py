"""The QP backend protocol: solve a :class:`~footfall.wbc.qp.QpProblem`, report a status.

A backend never raises for a numerical failure: :meth:`QpSolver.solve` catches what the
solver raises, refuses non-finite results, times the call and returns a
:class:`QpSolution` whose :class:`SolveStatus` says what happened. After a failure the
backend's warm start is dropped (:meth:`QpSolver.reset`), so the next solve starts cold.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum

from footfall import _core
from footfall._checks import all_finite
from footfall._typing import FloatArray
from footfall.errors import FootfallError
from footfall.wbc.qp import QpProblem


class SolveStatus(Enum):
    """How a QP solve ended."""

    OPTIMAL = "optimal"
    """Solved; the solution is used."""
    FAILED = "failed"
    """The solver reported no solution (infeasible, iteration limit, bad setup)."""
    ERROR = "error"
    """The solver raised an error."""
    NON_FINITE = "non-finite"
    """The solver returned NaN or infinity."""


@dataclass(frozen=True)
class QpSolution:
    """Result of one QP solve.

    Attributes
    ----------
    u
        Optimal inputs, or None when the solve failed.
    solve_time
        Wall time of the solver call [s]; through :meth:`QpSolver.solve_compiled` of a
        backend compiled into the core, forming H and f there too.
    status
        How it ended.
    message
        Why it failed, in the solver's words; empty when optimal.
    """

    u: FloatArray | None
    solve_time: float
    status: SolveStatus
    message: str = ""


class QpSolver(ABC):
    """A QP backend, registered by name in :mod:`footfall.wbc.solvers`.

    Every subclass is registered (those in that package's modules are imported there): it
    answers to :meth:`registry_names` and is built by :meth:`from_name`.

    Attributes
    ----------
    name
        Its registry name.
    """

    name: str

    @classmethod
    def registry_names(cls) -> tuple[str, ...]:
        """Return the names this backend is found by (default: its ``name``)."""
        return (cls.name,)

    @classmethod
    def from_name(cls, name: str) -> QpSolver:
        """Return a new backend for one of its :meth:`registry_names` (default: ``cls()``)."""
        return cls()

    def solve(self, problem: QpProblem) -> QpSolution:
        """Solve the problem; never raises for a numerical failure (see ``status``)."""
        return self._timed(lambda: self._solve(problem))

    def solve_compiled(self, qp: _core.WholeBodyQp, joint_limits: bool) -> QpSolution:
        """Solve the QP that the compiled builder ``qp`` holds, its rows added, as :meth:`solve`.

        ``joint_limits``: with the attractor rows of ``WholeBodyQp.problem``. By default the
        problem is copied out of the core and solved by :meth:`solve`; a backend compiled
        into the core solves it there.
        """
        return self.solve(QpProblem(*qp.problem(joint_limits)))

    def _timed(self, solve: Callable[[], FloatArray | tuple[SolveStatus, str]]) -> QpSolution:
        """Return the solution of ``solve()`` (see :meth:`_solve`), timed and checked."""
        start = time.perf_counter()
        try:
            outcome = solve()
        except FootfallError:  # bad input (a compiled backend forms the problem itself): raised
            raise
        except (ValueError, ArithmeticError, RuntimeError) as error:  # backend-level failure
            outcome = SolveStatus.ERROR, f"solver error: {error}"
        elapsed = time.perf_counter() - start
        if not isinstance(outcome, tuple) and not all_finite(outcome):
            outcome = SolveStatus.NON_FINITE, "solver returned non-finite values"
        if isinstance(outcome, tuple):
            self.reset()  # the next solve starts cold
            return QpSolution(None, elapsed, *outcome)
        return QpSolution(outcome, elapsed, SolveStatus.OPTIMAL)

    @abstractmethod
    def _solve(self, problem: QpProblem) -> FloatArray | tuple[SolveStatus, str]:
        """Return the optimal u, or the failure's status and message."""

    @abstractmethod
    def reset(self) -> None:
        """Forget the warm start: the next solve starts cold."""
