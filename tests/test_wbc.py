from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from footfall.errors import InvalidInputError, NonFiniteValueError, ShapeMismatchError
from footfall.math import QuaternionPoint, damped_pseudo_inverse, from_rotation_matrix
from footfall.robot import G1, TALOS, RobotModel
from footfall.wbc import (
    QpSolver,
    Task,
    WbcGains,
    WbcReferences,
    WholeBodyController,
    acceleration_task,
    assemble,
    contact_maps,
)


@pytest.fixture(scope="module", params=["talos", "g1"])
def robot(request: pytest.FixtureRequest) -> RobotModel:
    return RobotModel(TALOS if request.param == "talos" else G1)


def standing_references(robot: RobotModel, lateral_force: float = 0.0) -> WbcReferences:
    torso = robot.frame_placement(robot.description.torso_frame).rotation
    force = np.array([0.0, lateral_force, robot.total_mass * 9.81])
    return WbcReferences(
        force,
        ("left", "right"),
        {},
        QuaternionPoint(from_rotation_matrix(torso), np.zeros(4), np.zeros(4)),
    )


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
    controller = WholeBodyController(robot)
    result = controller.solve(standing_references(robot, 30.0))
    assert result.status == "optimal"
    maps = contact_maps(robot, tuple(controller.contacts[s] for s in ("left", "right")))
    tau = np.concatenate((np.zeros(6), result.torques)) + maps.generalized @ result.forces
    data = robot.model.createData()
    qdd = pin.aba(robot.model, data, q, v, tau)  # Pinocchio's forward dynamics
    np.testing.assert_allclose(result.accelerations, qdd, atol=1e-8, rtol=1e-8)


def test_friction_pyramids_and_torque_limits_hold(robot: RobotModel) -> None:
    q, v = perturbed_state(robot)
    robot.update(q, v)
    controller = WholeBodyController(robot)
    result = controller.solve(standing_references(robot, 0.25 * robot.total_mass * 9.81))
    assert np.all(np.abs(result.torques) <= robot.torque_limits + 1e-9)
    assert np.all(result.forces >= -1e-9)
    mu = controller.gains.friction
    for side, wrench in result.wrenches.items():
        normal = robot.frame_placement(controller.contacts[side].frame).rotation[:, 2]
        f_n = wrench[:3] @ normal
        f_t = np.linalg.norm(wrench[:3] - f_n * normal)
        assert f_n >= -1e-9
        assert f_t <= mu * f_n + 1e-6  # the pyramid lies inside the cone


def test_without_active_inequalities_the_qp_is_the_damped_pseudo_inverse(robot: RobotModel) -> None:
    q = robot.reference_configuration
    robot.update(q, np.zeros(robot.nv))
    controller = WholeBodyController(robot)
    references = standing_references(robot)
    tasks = controller.build(references).tasks
    result = controller.solve(references)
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
    contact = WholeBodyController(robot).contacts["left"]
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
    controller = WholeBodyController(robot)
    maps = contact_maps(robot, tuple(controller.contacts[s] for s in ("left", "right")))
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
    daqp, proxqp = WholeBodyController(robot), WholeBodyController(robot, backend="proxqp")
    q, v = perturbed_state(robot)
    for k in range(3):  # the second and third solves are warm-started
        robot.update(q, v * (1.0 + 0.1 * k))
        references = standing_references(robot, 20.0 * k)
        a, b = daqp.solve(references), proxqp.solve(references)
        assert a.status == b.status == "optimal"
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
        tasks = WholeBodyController(robot, gains).build(standing_references(robot)).tasks
        return next(task.weights for task in tasks if task.name == "posture")

    default = posture_weights(WbcGains())
    assert np.all(default[legs] == WbcGains().posture_weight)
    assert np.all(default[~legs] == robot.description.upper_body_posture_weight)
    given = posture_weights(WbcGains(upper_body_posture_weight=0.5))
    assert np.all(given[~legs] == 0.5)
    assert np.all(given[legs] == WbcGains().posture_weight)


def test_bad_task_weights_are_refused_by_name(robot: RobotModel) -> None:
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    controller = WholeBodyController(robot)
    dynamics = controller.build(standing_references(robot)).dynamics
    J = robot.frame_jacobian(controller.contacts["left"].frame)
    drift = robot.frame_drift(controller.contacts["left"].frame)
    with pytest.raises(ShapeMismatchError, match=r"weight must have shape \(6,\)"):
        acceleration_task("foot", J, drift, np.zeros(6), dynamics, np.ones(5))
    with pytest.raises(NonFiniteValueError, match="weight"):
        acceleration_task("foot", J, drift, np.zeros(6), dynamics, float("nan"))
    task = acceleration_task("foot", J, drift, np.zeros(6), dynamics, np.arange(1.0, 7.0))
    assert task.weights.shape == (6,)


def test_warm_started_daqp_agrees_with_cold_solves(robot: RobotModel) -> None:
    """One reused DAQP workspace across changing problems, against a fresh one each time.

    The stance goes from both feet to the left, the right (the same dimensions, another
    active set) and back to both.
    """
    warm = WholeBodyController(robot)
    q, v = perturbed_state(robot)
    for k, stance in enumerate([("left", "right"), ("left",), ("right",), ("left", "right")]):
        robot.update(q, v * (1.0 - 0.2 * k))
        references = replace(standing_references(robot, 15.0 * k), stance=stance)
        problem = warm.build(references).problem
        a, b = warm.solver.solve(problem), QpSolver().solve(problem)
        assert a.u is not None
        assert b.u is not None
        np.testing.assert_allclose(a.u, b.u, rtol=1e-6, atol=1e-6 * np.abs(b.u).max())


def test_assemble_refuses_a_regularization_that_is_not_positive() -> None:
    task = Task("t", np.eye(2), np.ones(2), np.ones(2))
    bounds = (-np.ones(2), np.ones(2))
    with pytest.raises(InvalidInputError, match="positive weights"):
        assemble([task], np.array([1.0, 0.0]), *bounds)
    with pytest.raises(InvalidInputError, match="at least one task"):
        assemble([], np.ones(2), *bounds)


def test_contact_corners_are_the_sole_inset_by_the_robots_margin(robot: RobotModel) -> None:
    sole = robot.description.sole
    default = WholeBodyController(robot).contacts["left"].corners
    np.testing.assert_array_equal(default, sole.corners(robot.description.sole_margin))
    given = WholeBodyController(robot, WbcGains(sole_margin=0.0)).contacts["left"].corners
    np.testing.assert_array_equal(given, sole.corners())
