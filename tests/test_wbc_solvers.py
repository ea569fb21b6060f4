"""QP backends by name: the registry, agreement with DAQP, failures and the fallback."""

import numpy as np
import pytest

from footfall.errors import SolverNotFoundError
from footfall.robot import TALOS, RobotModel
from footfall.wbc import (
    QpProblem,
    QpSolver,
    SolveStatus,
    available_solvers,
    get_solver,
    hold_standing,
    standard_controller,
)
from footfall.wbc.solvers import DaqpSolver, QpsolversSolver


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    robot = RobotModel(TALOS)
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    return robot


@pytest.fixture(scope="module")
def standing(robot: RobotModel) -> QpProblem:
    wbc = standard_controller(robot)
    return wbc.controller.build(hold_standing(wbc, (20.0, -10.0))).problem


def test_an_unknown_solver_is_refused_by_name_with_the_known_ones(robot: RobotModel) -> None:
    with pytest.raises(
        SolverNotFoundError, match=r"unknown QP solver 'gurobi'; known: daqp, proxqp"
    ):
        get_solver("gurobi")
    with pytest.raises(SolverNotFoundError, match="qpsolvers:nonesuch"):
        get_solver("qpsolvers:nonesuch")
    with pytest.raises(SolverNotFoundError, match="daqp:fast"):
        get_solver("daqp:fast")
    with pytest.raises(SolverNotFoundError):
        standard_controller(robot, solver="gurobi")


def test_the_registry_lists_daqp_proxqp_and_the_installed_qpsolvers() -> None:
    import qpsolvers

    names = available_solvers()
    assert names[:2] == ("daqp", "proxqp")
    assert {f"qpsolvers:{name}" for name in qpsolvers.available_solvers} <= set(names)
    for name in names:
        assert get_solver(name).name == name


LOOSE = {"qpsolvers:proxqp": 2e-2}
"""Relative torque tolerances of backends at looser defaults (ProxQP through qpsolvers:
eps_abs = 1e-3); the others agree to 2e-4."""


@pytest.mark.parametrize("name", available_solvers())
def test_every_backend_agrees_with_daqp_on_a_standing_qp(name: str, standing: QpProblem) -> None:
    reference = get_solver("daqp").solve(standing)
    solution = get_solver(name).solve(standing)
    assert reference.u is not None
    assert solution.status is SolveStatus.OPTIMAL
    assert solution.u is not None
    assert solution.message == ""
    # ProxQP stops at eps_abs = 1e-7 on its KKT residuals: relative errors up to ~5e-5.
    scale = LOOSE.get(name, 2e-4) * np.abs(reference.u).max()
    np.testing.assert_allclose(solution.u, reference.u, atol=scale)


def test_settings_reach_the_qpsolvers_solver(standing: QpProblem) -> None:
    reference = get_solver("daqp").solve(standing)
    solution = QpsolversSolver("proxqp", eps_abs=1e-7, eps_rel=0.0).solve(standing)
    assert reference.u is not None
    assert solution.u is not None
    np.testing.assert_allclose(solution.u, reference.u, atol=2e-4 * np.abs(reference.u).max())


def test_the_qpsolvers_fallback_solves_with_quadprog(standing: QpProblem) -> None:
    pytest.importorskip("quadprog", reason="quadprog (the dev extra) is not installed")
    reference = get_solver("daqp").solve(standing)
    solution = get_solver("qpsolvers:quadprog").solve(standing)
    assert reference.u is not None
    assert solution.u is not None
    # Goldfarb–Idnani against the active set: H's condition number (~1e12) leaves ~3e-6.
    np.testing.assert_allclose(solution.u, reference.u, atol=1e-5 * np.abs(reference.u).max())


# Not the warm-started ProxQP at eps_abs = 1e-7: it gives up on an infeasible problem only at
# its cap of 10⁴ iterations, minutes here (through qpsolvers, at 1e-3, in 0.1 s).
@pytest.mark.parametrize("name", [name for name in available_solvers() if name != "proxqp"])
def test_an_infeasible_qp_fails_with_a_status_and_the_next_solve_starts_cold(
    name: str, standing: QpProblem
) -> None:
    solver = get_solver(name)
    assert solver.solve(standing).status is SolveStatus.OPTIMAL
    row = np.zeros((1, standing.H.shape[0]))
    row[0, 0] = 1.0  # a general row asking the first torque above its upper bound
    above = standing.upper[:1] + 1.0
    infeasible = standing._replace(
        A=np.vstack((standing.A, row)),
        a_lower=np.concatenate((standing.a_lower, above)),
        a_upper=np.concatenate((standing.a_upper, above + 1.0)),
    )
    failed = solver.solve(infeasible)
    assert failed.u is None
    assert failed.status in (SolveStatus.FAILED, SolveStatus.ERROR)
    assert failed.message
    assert solver.solve(standing).status is SolveStatus.OPTIMAL


class Flaky(QpSolver):
    """DAQP that fails when told to: a backend is one small class."""

    name = "flaky"

    def __init__(self) -> None:
        self.daqp = DaqpSolver()
        self.fail = False

    def reset(self) -> None:
        self.daqp.reset()

    def _solve(self, problem: QpProblem) -> np.ndarray | tuple[SolveStatus, str]:
        if self.fail:
            return SolveStatus.FAILED, "told to fail"
        return self.daqp._solve(problem)


def test_after_a_failure_the_controller_sends_the_last_torques_clipped(robot: RobotModel) -> None:
    flaky = Flaky()
    wbc = standard_controller(robot, solver=flaky)
    contacts = hold_standing(wbc)
    flaky.fail = True
    first = wbc.controller.solve(contacts)
    assert first.status is SolveStatus.FAILED
    assert first.message == "fallback: told to fail"
    np.testing.assert_array_equal(first.torques, 0.0)  # no valid solution yet
    flaky.fail = False
    good = wbc.controller.solve(contacts)
    assert good.status is SolveStatus.OPTIMAL
    flaky.fail = True
    again = wbc.controller.solve(contacts)
    np.testing.assert_array_equal(again.torques, good.torques)  # within the limits already
    assert again.wrenches == {}
    np.testing.assert_array_equal(again.forces, 0.0)
    np.testing.assert_array_equal(again.contact_force, 0.0)


def test_a_new_backend_is_a_subclass_and_nothing_else() -> None:
    from footfall.wbc.qp import QpProblem
    from footfall.wbc.solvers import QpSolver, available_solvers, get_solver
    from footfall.wbc.solvers.base import SolveStatus as Status

    class Refusing(QpSolver):
        """A backend that never solves, defined here: no registry edit."""

        name = "test-refusing"

        def _solve(self, problem: QpProblem) -> tuple[Status, str]:
            return Status.FAILED, "refuses everything"

        def reset(self) -> None:
            """Nothing to forget."""

    assert "test-refusing" in available_solvers()
    backend = get_solver("test-refusing")
    assert isinstance(backend, Refusing)
    assert get_solver("test-refusing") is not backend  # a fresh one each time
