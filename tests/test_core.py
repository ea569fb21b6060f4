"""footfall._core: the compiled tick's formulas against their definitions, and its checks.

The task rows, contact maps and input dynamics are checked through the controller in
test_wbc.py and test_wbc_tasks.py (finite differences, forward dynamics, Pinocchio's own
results); here the QP assembly against the cost it stands for, the refusal of bad shapes,
the DAQP workspace's warm start, and a task written in Python beside the compiled ones.
"""

import os
from pathlib import Path

import numpy as np
import pytest

from footfall import _core
from footfall._build import require_current_core, stale_sources
from footfall.errors import InvalidInputError
from footfall.robot import TALOS, RobotModel
from footfall.wbc import (
    SolveStatus,
    Task,
    TaskContext,
    TaskRows,
    hold_standing,
    standard_controller,
)


def random_tasks(seed: int) -> tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]:
    rng = np.random.default_rng(seed)
    maps = [rng.standard_normal((rows, 9)) for rows in (6, 3, 9)]
    return (
        maps,
        [rng.standard_normal((D.shape[0],)) for D in maps],
        [rng.uniform(0.1, 10.0, (D.shape[0],)) for D in maps],
    )


@pytest.mark.parametrize("seed", range(3))
def test_assembled_cost_is_the_weighted_task_error(seed: int) -> None:
    """½ uᵀHu − fᵀu + ½ Σ dᵀWd = ½ Σ (Du − d)ᵀ W (Du − d) + ½ uᵀ W_reg u (4.29)–(4.30)."""
    maps, targets, weights = random_tasks(seed)
    regularization = np.linspace(1e-3, 1e-2, 9)
    H, f = _core.assemble(maps, targets, weights, regularization)
    rng = np.random.default_rng(100 + seed)
    for u in rng.standard_normal((5, 9)):
        errors = sum(
            (w * (D @ u - d) ** 2).sum() for D, d, w in zip(maps, targets, weights, strict=True)
        )
        constant = sum((w * d**2).sum() for d, w in zip(targets, weights, strict=True))
        expected = 0.5 * errors + 0.5 * (regularization * u**2).sum()
        np.testing.assert_allclose(0.5 * u @ H @ u - f @ u + 0.5 * constant, expected, rtol=1e-12)
    np.testing.assert_allclose(H, H.T, rtol=0.0, atol=1e-14 * np.abs(H).max())


def test_assemble_takes_arrays_of_any_layout_and_type() -> None:
    maps, targets, weights = random_tasks(7)
    regularization = np.full(9, 1e-3)
    H, f = _core.assemble(maps, targets, weights, regularization)
    fortran = [np.asfortranarray(D) for D in maps]
    strided = [np.repeat(d, 2)[::2] for d in targets]  # a view with a stride of two
    H2, f2 = _core.assemble(fortran, strided, weights, regularization)
    np.testing.assert_allclose(H2, H, rtol=1e-14)
    np.testing.assert_allclose(f2, f, rtol=1e-14)
    identity = np.eye(9, dtype=np.int64)  # converted to float64
    H3, _ = _core.assemble([identity], [np.ones(9)], [np.ones(9)], regularization)  # type: ignore[list-item]
    np.testing.assert_allclose(H3, np.eye(9) + np.diag(regularization))
    with pytest.raises(TypeError, match="numeric arrays"):
        _core.assemble(maps, targets, [list(w) for w in weights], regularization)  # type: ignore[misc]


def test_negative_task_weights_are_refused() -> None:
    """H is formed from √W_i D_i: a negative weight would make it indefinite, and is refused."""
    maps, targets, weights = random_tasks(1)
    weights[1][0] = -1.0
    with pytest.raises(InvalidInputError, match="task weights must be >= 0"):
        _core.assemble(maps, targets, weights, np.ones(9))


def test_inconsistent_shapes_are_refused() -> None:
    maps, targets, weights = random_tasks(0)
    with pytest.raises(ValueError, match="inconsistent shapes"):
        _core.assemble(maps, targets[::-1], weights, np.ones(9))
    with pytest.raises(ValueError, match="one map, target and weight"):
        _core.assemble(maps, targets[:2], weights, np.ones(9))
    Q, qdd = np.ones((12, 10)), np.zeros(12)
    with pytest.raises(ValueError, match="inconsistent shapes"):
        _core.acceleration_rows(
            np.ones((6, 11)), np.zeros(6), np.zeros(6), Q, qdd, np.ones(6), per_input_change=True
        )
    with pytest.raises(ValueError, match="one weight per row"):
        _core.input_change_weights(np.ones((3, 4)), np.ones(4))
    with pytest.raises(ValueError, match="inconsistent shapes"):
        _core.DaqpWorkspace().solve(
            np.eye(3), np.ones(2), -np.ones(3), np.ones(3), np.ones((1, 3)), -np.ones(1), np.ones(1)
        )


def test_per_input_change_weights_divide_by_the_rows_squared_norms() -> None:
    rng = np.random.default_rng(3)
    J, Q = rng.standard_normal((6, 12)), rng.standard_normal((12, 10))
    weights = np.arange(1.0, 7.0)
    args = (J, np.zeros(6), np.zeros(6), Q, np.zeros(12), weights)
    D, _, scaled = _core.acceleration_rows(*args, True)
    _, _, plain = _core.acceleration_rows(*args, False)
    np.testing.assert_allclose(D, J @ Q, rtol=1e-13)
    np.testing.assert_allclose(scaled, weights / (D**2).sum(axis=1), rtol=1e-13)
    np.testing.assert_array_equal(plain, weights)
    np.testing.assert_allclose(_core.input_change_weights(D, weights), scaled, rtol=1e-15)


def box_qp(shift: float) -> tuple[np.ndarray, ...]:
    """A QP whose minimiser leaves the box on most axes: most bounds active."""
    rng = np.random.default_rng(5)
    B = rng.standard_normal((12, 8))
    H = B.T @ B + np.eye(8)
    f = H @ np.full(8, 2.0 + shift)  # unconstrained minimiser: 2 + shift on every axis
    A = np.ones((1, 8))
    return H, f, -np.ones(8), np.ones(8), A, np.array([-4.0]), np.array([4.0])


def test_a_warm_workspace_starts_from_its_last_working_set() -> None:
    workspace = _core.DaqpWorkspace()
    cold_flag, u, cold_iterations, _ = workspace.solve(*box_qp(0.0))
    assert cold_flag == 1
    assert cold_iterations >= 4  # the active bounds are added one by one
    flag, u_warm, warm_iterations, _ = workspace.solve(*box_qp(0.01))
    assert flag == 1
    assert warm_iterations < cold_iterations
    _, u_fresh, _, _ = _core.DaqpWorkspace().solve(*box_qp(0.01))
    np.testing.assert_allclose(u_warm, u_fresh, atol=1e-12)
    workspace.reset()
    _, _, iterations, _ = workspace.solve(*box_qp(0.01))
    assert iterations == cold_iterations  # reset: cold again
    assert np.all(np.abs(u) <= 1.0 + 1e-9)


class ComAccelerationTask(Task):
    """A task a user writes in Python: the CoM acceleration ẍ = J_com q̈ + (J̇v)_com."""

    def __init__(self, desired: np.ndarray, weight: float) -> None:
        self.name = "com_acceleration"
        self.desired, self.weight = desired, weight

    def rows(self, context: TaskContext) -> TaskRows:
        robot, dynamics = context.robot, context.dynamics
        J = robot.com_jacobian
        drift = robot.centroidal_drift[:3] / robot.total_mass  # ṁc̈ at q̈ = 0, per mass
        D = J @ dynamics.Q
        d = self.desired - drift - J @ dynamics.multibody_acceleration
        return TaskRows(self.name, D, d, np.full(3, self.weight))


def test_a_task_written_in_python_plugs_in_beside_the_compiled_ones() -> None:
    robot = RobotModel(TALOS)
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    desired = np.array([0.3, -0.2, 0.0])  # [m/s²]
    results = []
    for weight in (0.0, 1e6):
        wbc = standard_controller(robot, extra_tasks=[ComAccelerationTask(desired, weight)])
        contacts = hold_standing(wbc)
        wbc.com_wrench.external_force = None  # the CoM is left to the Python task
        result = wbc.controller.solve(contacts)
        assert result.status is SolveStatus.OPTIMAL
        com_acceleration = robot.com_jacobian @ result.accelerations  # v = 0: no drift
        results.append(np.linalg.norm(com_acceleration - desired))
    assert results[1] < 1e-2 * results[0]


def test_a_core_older_than_a_source_is_named_as_stale(tmp_path: Path) -> None:
    sources, module = tmp_path / "core", tmp_path / "_core.so"
    sources.mkdir()
    for name in ("wbc.cpp", "wbc.hpp"):
        (sources / name).write_text("")
    module.write_bytes(b"")
    os.utime(sources / "wbc.cpp", (1000.0, 1000.0))
    os.utime(sources / "wbc.hpp", (3000.0, 3000.0))
    os.utime(module, (2000.0, 2000.0))
    assert stale_sources(sources, module) == ["wbc.hpp"]
    os.utime(module, (4000.0, 4000.0))  # rebuilt
    assert stale_sources(sources, module) == []
    assert stale_sources(tmp_path / "absent", module) == []  # an installed wheel


def test_this_checkouts_core_is_current() -> None:
    require_current_core()  # the editable install rebuilt it, or the import failed
