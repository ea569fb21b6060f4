from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from footfall import _core
from footfall.errors import (
    InvalidGainError,
    InvalidInputError,
    NonFiniteValueError,
    ShapeMismatchError,
)
from footfall.math import QuaternionPoint, damped_pseudo_inverse, from_rotation_matrix
from footfall.robot import G1, TALOS, RobotModel
from footfall.wbc import (
    FrameReference,
    FrameTask,
    SolveStatus,
    StandardWbc,
    Task,
    TaskContext,
    TaskRows,
    WbcGains,
    WbcResult,
    acceleration_rows,
    assemble,
    contact_maps,
    get_solver,
    hold_standing,
    input_dynamics,
    standard_controller,
)


@pytest.fixture(scope="module", params=["talos", "g1"])
def robot(request: pytest.FixtureRequest) -> RobotModel:
    return RobotModel(TALOS if request.param == "talos" else G1)


LEFT, RIGHT = "footfall_left_sole", "footfall_right_sole"
BOTH = (LEFT, RIGHT)


def stand(wbc: StandardWbc, lateral_force: float = 0.0) -> None:
    hold_standing(wbc, (0.0, lateral_force))


def standing_solve(wbc: StandardWbc, lateral_force: float = 0.0) -> WbcResult:
    stand(wbc, lateral_force)
    return wbc.controller.solve(BOTH)


def perturbed_state(robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(4)
    q = robot.reference_configuration.copy()
    q[7:] += rng.uniform(-0.05, 0.05, robot.nq - 7)
    return q, rng.normal(scale=0.1, size=robot.nv)


def test_solution_accelerations_equal_forward_dynamics_with_the_contact_forces(
    robot: RobotModel,
) -> None:
    q, v = perturbed_state(robot)
    robot.update(q, v)
    wbc = standard_controller(robot)
    controller = wbc.controller
    result = standing_solve(wbc, 30.0)
    assert result.status is SolveStatus.OPTIMAL
    maps = contact_maps(robot, tuple(controller.contacts[s] for s in BOTH))
    tau = np.concatenate((np.zeros(6), result.torques)) + maps.generalized @ result.forces
    data = robot.model.createData()
    qdd = pin.aba(robot.model, data, q, v, tau)  # Pinocchio's forward dynamics
    np.testing.assert_allclose(result.accelerations, qdd, atol=1e-8, rtol=1e-8)


def test_a_com_force_in_the_dynamics_is_a_heavier_robots_missing_weight(
    robot: RobotModel,
) -> None:
    # A robot with every body's mass and inertia × 1.1: at rest its h is Pinocchio's
    # gravity of that scaled model. The controller's nominal model with the observer's
    # estimate F̂ = 0.1 m g (down) on its CoM must predict the same free acceleration.
    q, _ = perturbed_state(robot)
    v = np.zeros(robot.nv)
    robot.update(q, v)
    heavier = robot.model.copy()
    for index, inertia in enumerate(heavier.inertias):
        heavier.inertias[index] = pin.Inertia(
            1.1 * inertia.mass, inertia.lever, 1.1 * inertia.inertia
        )
    gravity_heavier = pin.computeGeneralizedGravity(heavier, heavier.createData(), q)
    maps = contact_maps(robot, ())
    missing_weight = np.array([0.0, 0.0, -0.1 * robot.total_mass * 9.81])
    nominal = input_dynamics(robot, maps).multibody_acceleration
    estimated = input_dynamics(robot, maps, missing_weight).multibody_acceleration
    expected = -robot.inverse_mass_matrix @ gravity_heavier
    assert not np.allclose(nominal, expected, atol=1e-3)  # the missing weight matters
    np.testing.assert_allclose(estimated, expected, atol=1e-8)


def test_friction_pyramids_and_torque_limits_hold(robot: RobotModel) -> None:
    q, v = perturbed_state(robot)
    robot.update(q, v)
    wbc = standard_controller(robot)
    controller = wbc.controller
    result = standing_solve(wbc, 0.25 * robot.total_mass * 9.81)
    assert np.all(np.abs(result.torques) <= robot.torque_limits + 1e-9)
    assert np.all(result.forces >= -1e-9)
    mu = controller.gains.friction
    for side, wrench in result.wrenches.items():
        normal = robot.frame_placement(controller.contacts[side].frame).rotation[:, 2]
        f_n = wrench[:3] @ normal
        f_t = np.linalg.norm(wrench[:3] - f_n * normal)
        assert f_n >= -1e-9
        assert f_t <= mu * f_n + 1e-6  # the pyramid lies inside the cone


def test_the_contact_force_is_the_force_of_the_contact_wrenches(robot: RobotModel) -> None:
    q, v = perturbed_state(robot)
    robot.update(q, v)
    wbc = standard_controller(robot)
    result = standing_solve(wbc, 0.25 * robot.total_mass * 9.81)
    summed = np.sum([wrench[:3] for wrench in result.wrenches.values()], axis=0)
    np.testing.assert_array_equal(result.contact_force, summed)
    # The force rows of the CoM wrench map (4.4) applied to ρ: the same sum, formed apart.
    com_wrench = wbc.controller.build(BOTH).maps.com_wrench
    np.testing.assert_allclose(result.contact_force, com_wrench[:3] @ result.forces, atol=1e-9)
    assert result.contact_force[2] > 0.5 * robot.total_mass * 9.81  # it carries the robot
    assert not result.contact_force.flags.writeable  # shared: the next tick's applied force


class NegativeRows(Task):
    """A task that hands the compiled QP a row of negative weight, past task_weights."""

    name = "negative"

    def rows(self, context: TaskContext) -> TaskRows | None:
        return None

    def add_rows(self, context: TaskContext, qp: _core.WholeBodyQp) -> bool:
        qp.add_rows(np.zeros((1, qp.n_u)), np.zeros(1), np.array([-1.0]))
        return True


def test_a_negative_task_weight_is_refused_by_name_however_it_reaches_the_qp(
    robot: RobotModel,
) -> None:
    with pytest.raises(InvalidGainError, match=r"task weights must be >= 0"):
        FrameTask("torso", -1.0, (-10.0, -10.0))
    with pytest.raises(InvalidGainError, match=r"task weights must be >= 0"):
        FrameTask("torso", [1.0, -1.0, 1.0, 1.0, 1.0, 1.0], (-10.0, -10.0))
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    for backend in ("daqp", "proxqp"):  # formed in the core, or copied out first
        wbc = standard_controller(robot, solver=backend)
        wbc.controller.tasks.append(NegativeRows())
        stand(wbc)
        with pytest.raises(InvalidInputError, match=r"task weights must be >= 0"):
            wbc.controller.solve(BOTH)


def test_without_active_inequalities_the_qp_is_the_damped_pseudo_inverse(robot: RobotModel) -> None:
    q = robot.reference_configuration
    robot.update(q, np.zeros(robot.nv))
    wbc = standard_controller(robot)
    controller = wbc.controller
    stand(wbc)
    tasks = controller.build(BOTH).tasks
    result = controller.solve(BOTH)
    D = np.vstack([t.D for t in tasks])
    d = np.concatenate([t.d for t in tasks])
    W = np.concatenate([t.weights for t in tasks])
    n_act, gains = robot.nv - 6, controller.gains
    regularization = np.concatenate(
        (
            np.full(n_act, gains.torque_regularization),
            np.full(D.shape[1] - n_act, gains.force_regularization),
        )
    )  # (4.28)
    u = damped_pseudo_inverse(D, W, regularization) @ d  # (3.49)
    assert np.all(u[n_act:] > 0.0)  # standing: no contact force at its bound,
    assert np.all(np.abs(u[:n_act]) < robot.torque_limits)  # no torque at its limit
    solved = np.concatenate((result.torques, result.forces))
    np.testing.assert_allclose(solved, u, rtol=1e-6, atol=1e-6 * np.abs(u).max())


def test_contact_maps_equal_corner_jacobians_by_finite_differences(robot: RobotModel) -> None:
    q, v = perturbed_state(robot)
    robot.update(q, v)
    contact = standard_controller(robot).controller.contacts[LEFT]
    maps = contact_maps(robot, (contact,))
    frame = robot.frame_id(contact.frame)
    data = robot.model.createData()

    def corners(qq: np.ndarray) -> np.ndarray:
        pin.framesForwardKinematics(robot.model, data, qq)
        placement = data.oMf[frame]
        return np.array([placement.act(c) for c in contact.corners])

    step = 1e-7
    base = corners(q)
    # Columns of the corners' translational Jacobians, by differences along the manifold.
    J = np.stack(
        [
            (corners(pin.integrate(robot.model, q, step * np.eye(robot.nv)[k])) - base) / step
            for k in range(robot.nv)
        ],
        axis=-1,
    )  # (corners, 3, nv)
    rho = np.random.default_rng(1).uniform(0.0, 50.0, contact.size)
    directions = maps.sole_wrenches[0][:3].T  # u_i, corner by corner, edge by edge
    forces = directions * rho[:, None]  # (n_rho, 3)
    expected = sum(J[k // 4].T @ forces[k] for k in range(contact.size))
    np.testing.assert_allclose(maps.generalized @ rho, expected, atol=1e-4 * np.abs(expected).max())


def test_com_wrench_map_is_the_centroidal_momentum_rate_less_gravity(robot: RobotModel) -> None:
    q, v = perturbed_state(robot)
    robot.update(q, v)
    controller = standard_controller(robot).controller
    maps = contact_maps(robot, tuple(controller.contacts[s] for s in BOTH))
    rng = np.random.default_rng(2)
    rho = rng.uniform(0.0, 40.0, maps.generalized.shape[1])
    tau = np.concatenate((np.zeros(6), rng.normal(scale=5.0, size=robot.nv - 6)))
    data = robot.model.createData()
    qdd = pin.aba(robot.model, data, q, v, tau + maps.generalized @ rho)
    pin.computeCentroidalMomentumTimeVariation(robot.model, data, q, v, qdd)
    momentum_rate = np.array(data.dhg.vector)  # Pinocchio: [linear; angular] about the CoM
    gravity = np.concatenate((robot.total_mass * robot.model.gravity.linear, np.zeros(3)))
    np.testing.assert_allclose(maps.com_wrench @ rho, momentum_rate - gravity, atol=1e-8)


def test_proxqp_warm_started_agrees_with_daqp(robot: RobotModel) -> None:
    daqp, proxqp = standard_controller(robot), standard_controller(robot, solver="proxqp")
    q, v = perturbed_state(robot)
    for k in range(3):  # the second and third solves are warm-started
        robot.update(q, v * (1.0 + 0.1 * k))
        a, b = standing_solve(daqp, 20.0 * k), standing_solve(proxqp, 20.0 * k)
        assert a.status is b.status is SolveStatus.OPTIMAL
        scale = np.abs(a.torques).max()
        # ProxQP stops at eps_abs = 1e-7 on its KKT residuals; with task weights spread over
        # ten decades that leaves relative torque errors up to ~5e-5 (DAQP solves exactly).
        np.testing.assert_allclose(b.torques, a.torques, atol=2e-4 * scale)
        np.testing.assert_allclose(b.accelerations, a.accelerations, atol=1e-4)


def test_upper_body_posture_weight_defaults_to_the_robots(robot: RobotModel) -> None:
    """Legs at ``posture_weight``; arms, waist and head at the robot's weight unless given."""
    legs = robot.leg_joints()
    robot.update(robot.reference_configuration, np.zeros(robot.nv))

    def posture_weights(gains: WbcGains) -> np.ndarray:
        wbc = standard_controller(robot, gains)
        stand(wbc)
        tasks = wbc.controller.build(BOTH).tasks
        return next(task.weights for task in tasks if task.name == "posture")

    default = posture_weights(WbcGains())
    assert np.all(default[legs] == WbcGains().posture_weight)
    assert np.all(default[~legs] == robot.description.upper_body_posture_weight)
    given = posture_weights(WbcGains(upper_body_posture_weight=0.5))
    assert np.all(given[~legs] == 0.5)
    assert np.all(given[legs] == WbcGains().posture_weight)


def test_bad_task_weights_are_refused_by_name(robot: RobotModel) -> None:
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    wbc = standard_controller(robot)
    stand(wbc)
    dynamics = wbc.controller.build(BOTH).dynamics
    J = robot.frame_jacobian(LEFT)
    drift = robot.frame_drift(LEFT)
    with pytest.raises(ShapeMismatchError, match=r"weight must have shape \(6,\)"):
        acceleration_rows("foot", J, drift, np.zeros(6), dynamics, np.ones(5))
    with pytest.raises(NonFiniteValueError, match="weight"):
        acceleration_rows("foot", J, drift, np.zeros(6), dynamics, float("nan"))
    task = acceleration_rows("foot", J, drift, np.zeros(6), dynamics, np.arange(1.0, 7.0))
    assert task.weights.shape == (6,)


def test_warm_started_daqp_agrees_with_cold_solves(robot: RobotModel) -> None:
    """One reused DAQP workspace across changing problems, against a fresh one each time.

    The stance goes from both feet to the left, the right (the same dimensions, another
    active set) and back to both.
    """
    warm = standard_controller(robot)
    q, v = perturbed_state(robot)
    for k, stance in enumerate([BOTH, (LEFT,), (RIGHT,), BOTH]):
        robot.update(q, v * (1.0 - 0.2 * k))
        stand(warm, 15.0 * k)
        problem = warm.controller.build(stance).problem
        a, b = warm.controller.solver.solve(problem), get_solver("daqp").solve(problem)
        assert a.u is not None
        assert b.u is not None
        np.testing.assert_allclose(a.u, b.u, rtol=1e-6, atol=1e-6 * np.abs(b.u).max())


def test_assemble_refuses_a_regularization_that_is_not_positive() -> None:
    task = TaskRows("t", np.eye(2), np.ones(2), np.ones(2))
    bounds = (-np.ones(2), np.ones(2))
    with pytest.raises(InvalidInputError, match="positive weights"):
        assemble([task], np.array([1.0, 0.0]), *bounds)
    with pytest.raises(InvalidInputError, match="at least one task"):
        assemble([], np.ones(2), *bounds)


def test_contact_corners_are_the_sole_inset_by_the_robots_margin(robot: RobotModel) -> None:
    sole = robot.description.sole
    default = standard_controller(robot).controller.contacts[LEFT].corners
    np.testing.assert_array_equal(default, sole.corners(robot.description.sole_margin))
    given = standard_controller(robot, WbcGains(sole_margin=0.0)).controller.contacts[LEFT].corners
    np.testing.assert_array_equal(given, sole.corners())


def test_joint_limit_rows_the_torques_cannot_meet_are_dropped_not_the_tick(
    robot: RobotModel,
) -> None:
    """In flight, joints rushing at their limits need more torque than they have."""
    wbc = standard_controller(robot)
    model = robot.model
    q, v = robot.reference_configuration.copy(), np.zeros(robot.nv)
    q[7:] = model.upperPositionLimit[7:] - 0.004  # every joint 4 mrad from its limit,
    v[6:] = model.velocityLimit[6:]  # on its way there at full speed
    robot.update(q, v)
    problem = wbc.controller.build(()).problem
    assert wbc.controller.solver.solve(problem).u is None  # infeasible with the rows
    result = wbc.controller.solve(())
    assert result.status is SolveStatus.OPTIMAL
    assert result.joint_limits_relaxed
    assert np.all(np.abs(result.torques) <= robot.torque_limits + 1e-9)
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    assert not standing_solve(wbc).joint_limits_relaxed  # an ordinary tick keeps its rows


def test_without_torque_limits_the_qp_asks_what_the_task_needs(robot: RobotModel) -> None:
    """A sideways push of 1.5 body weights needs more than the joints have (Sec. 6.8's Toro)."""
    push = 1.5 * robot.total_mass * 9.81
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    limited = standard_controller(robot)
    free = standard_controller(
        robot, replace(WbcGains.for_robot(robot.description), torque_limits=False)
    )
    ratios = []
    for wbc in (limited, free):
        result = wbc.controller.solve(hold_standing(wbc, (0.0, push)))
        assert result.status is SolveStatus.OPTIMAL
        ratios.append(float(np.max(np.abs(result.torques) / robot.torque_limits)))
    assert ratios[0] == pytest.approx(1.0)
    assert ratios[1] > 1.5


class _RowsOnly:
    """A built-in task seen only through :meth:`Task.rows`, as a task written in Python is."""

    def __init__(self, task: Task) -> None:
        self.task = task
        self.name = task.name

    def rows(self, context: TaskContext) -> TaskRows | None:
        return self.task.rows(context)

    add_rows = Task.add_rows


def test_the_compiled_rows_equal_the_rows_formed_in_python(robot: RobotModel) -> None:
    """Each built-in task's compiled rows against its rows() copied into the QP."""
    q, v = perturbed_state(robot)
    robot.update(q, v)
    compiled = standard_controller(robot)
    python = standard_controller(robot)
    for wbc in (compiled, python):
        stand(wbc, 12.0)
        left = wbc.feet[LEFT]
        placement = robot.frame_placement(LEFT)
        left.reference = FrameReference(
            placement.translation + np.array([0.01, 0.0, 0.02]),
            np.array([0.1, 0.0, 0.0]),
            np.array([0.0, 0.0, 1.0]),
            QuaternionPoint(from_rotation_matrix(placement.rotation), np.zeros(4), np.zeros(4)),
        )
    python.controller.tasks = [_RowsOnly(task) for task in python.controller.tasks]  # type: ignore[misc]
    for stance in ((RIGHT,), BOTH):
        a, b = compiled.controller.build(stance), python.controller.build(stance)
        assert [t.name for t in a.tasks] == [t.name for t in b.tasks]
        for x, y in zip(a.tasks, b.tasks, strict=True):
            np.testing.assert_allclose(x.D, y.D, rtol=1e-12, atol=1e-12, err_msg=x.name)
            np.testing.assert_allclose(x.d, y.d, rtol=1e-12, atol=1e-9, err_msg=x.name)
            np.testing.assert_allclose(x.weights, y.weights, rtol=1e-12, err_msg=x.name)
        np.testing.assert_allclose(a.problem.H, b.problem.H, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(a.problem.a_upper, b.problem.a_upper, rtol=1e-12)


class _TwoBlocks(Task):
    """A task whose add_rows adds two blocks but reports one."""

    name = "two_blocks"

    def rows(self, context: TaskContext) -> TaskRows | None:
        return None

    def add_rows(self, context: TaskContext, qp: _core.WholeBodyQp) -> bool:
        n = qp.n_u
        for _ in range(2):
            qp.add_rows(np.eye(1, n), np.zeros(1), np.ones(1))
        return True


def test_tasks_that_break_the_protocol_are_refused_by_name(robot: RobotModel) -> None:
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    wbc = standard_controller(robot)
    with pytest.raises(InvalidInputError, match="Task instances"):
        type(wbc.controller)(robot, [object()], list(wbc.controller.contacts.values()))  # type: ignore[list-item]
    wbc.controller.tasks.append(_TwoBlocks())
    stand(wbc)
    with pytest.raises(InvalidInputError, match="'two_blocks': add_rows must add one block"):
        wbc.controller.solve(BOTH)
