"""Each task kind alone: a task at its target asks for nothing; rows against dynamics."""

import numpy as np
import pinocchio as pin
import pytest

from footfall.errors import InvalidInputError, NonFiniteValueError, NotUnitQuaternionError
from footfall.math import IDENTITY, QuaternionPoint, from_rotation_matrix
from footfall.robot import G1, TALOS, RobotModel, sole_frame_name
from footfall.wbc import (
    ComWrenchTask,
    FrameAxes,
    FrameReference,
    FrameTask,
    PostureTask,
    SoleContact,
    TaskContext,
    TaskRows,
    contact_maps,
    hold_standing,
    input_dynamics,
    sole_contacts,
    standard_controller,
)
from footfall.wbc.controller import WbcGains

HAND = "gripper_left_base_link"
POLES = (-25.0, -25.0)


@pytest.fixture(scope="module", params=["talos", "g1"])
def robot(request: pytest.FixtureRequest) -> RobotModel:
    return RobotModel(TALOS if request.param == "talos" else G1)


def context(robot: RobotModel, contacts: tuple[SoleContact, ...]) -> TaskContext:
    maps = contact_maps(robot, contacts)
    return TaskContext(robot, input_dynamics(robot, maps), maps)


def at_rest(robot: RobotModel) -> None:
    robot.update(robot.reference_configuration, np.zeros(robot.nv))


def moving(robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(7)
    q = robot.reference_configuration.copy()
    q[7:] += rng.uniform(-0.05, 0.05, robot.nq - 7)
    v = rng.normal(scale=0.2, size=robot.nv)
    robot.update(q, v)
    return q, v


def held_here(robot: RobotModel, frame: str) -> FrameReference:
    placement = robot.frame_placement(frame)
    orientation = QuaternionPoint(
        from_rotation_matrix(placement.rotation), np.zeros(4), np.zeros(4)
    )
    return FrameReference(placement.translation, np.zeros(3), np.zeros(3), orientation)


def desired_acceleration(
    robot: RobotModel, frame: str, axes: FrameAxes, rows: TaskRows, ctx: TaskContext
) -> np.ndarray:
    """a_des = d + J̇v + J q̈_MB (4.21): what the rows ask of the frame."""
    J = robot.frame_jacobian(frame)[axes.value]
    drift = robot.frame_drift(frame)[axes.value]
    return rows.d + drift + J @ ctx.dynamics.multibody_acceleration


@pytest.mark.parametrize("axes", list(FrameAxes))
def test_a_frame_task_at_its_target_asks_for_no_acceleration(
    robot: RobotModel, axes: FrameAxes
) -> None:
    at_rest(robot)
    frame = robot.description.torso_frame
    task = FrameTask(frame, 10.0, POLES, axes)
    ctx = context(robot, sole_contacts(robot, WbcGains()))
    assert task.rows(ctx) is None  # no reference: inactive
    task.reference = held_here(robot, frame)
    rows = task.rows(ctx)
    assert rows is not None
    assert rows.D.shape == (len(range(6)[axes.value]), ctx.dynamics.Q.shape[1])
    np.testing.assert_allclose(desired_acceleration(robot, frame, axes, rows, ctx), 0.0, atol=1e-9)


def test_a_frame_position_error_asks_for_the_pole_placement_acceleration(
    robot: RobotModel,
) -> None:
    at_rest(robot)
    frame = "footfall_left_sole" if robot.description is G1 else HAND
    task = FrameTask(frame, 1.0, POLES, FrameAxes.POSITION)
    offset = np.array([0.01, -0.02, 0.03])
    task.reference = FrameReference(robot.frame_placement(frame).translation + offset)
    rows = task.rows(context(robot, ()))
    assert rows is not None
    # (s + 25)² = s² + 50 s + 625: ẍ_des = −625 (x − x_ref) at rest.
    accel = desired_acceleration(robot, frame, FrameAxes.POSITION, rows, context(robot, ()))
    np.testing.assert_allclose(accel, 625.0 * offset, rtol=1e-9)


def test_frame_rows_equal_forward_dynamics(robot: RobotModel) -> None:
    """D u − d is the frame acceleration that u causes, less a_des: Pinocchio's ABA."""
    q, v = moving(robot)
    frame = robot.description.torso_frame
    task = FrameTask(frame, 1.0, POLES)
    task.reference = FrameReference(
        np.zeros(3), orientation=QuaternionPoint(IDENTITY, np.zeros(4), np.zeros(4))
    )
    contacts = sole_contacts(robot, WbcGains())
    ctx = context(robot, contacts)
    rows = task.rows(ctx)
    assert rows is not None
    rng = np.random.default_rng(3)
    n_act = robot.nv - 6
    u = np.concatenate(
        (rng.normal(scale=5.0, size=n_act), rng.uniform(0.0, 30.0, ctx.maps.generalized.shape[1]))
    )
    tau = np.concatenate((np.zeros(6), u[:n_act])) + ctx.maps.generalized @ u[n_act:]
    model, data = robot.model, robot.model.createData()
    pin.aba(model, data, q, v, tau)
    pin.forwardKinematics(model, data, q, v, data.ddq)
    pin.updateFramePlacements(model, data)
    acceleration = pin.getFrameClassicalAcceleration(
        model, data, robot.frame_id(frame), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    ).vector
    a_des = desired_acceleration(robot, frame, FrameAxes.POSE, rows, ctx)
    np.testing.assert_allclose(rows.D @ u - rows.d, acceleration - a_des, atol=1e-7)


def test_a_frame_task_refuses_a_reference_without_the_part_it_controls(
    robot: RobotModel,
) -> None:
    at_rest(robot)
    ctx = context(robot, ())
    orientation = FrameTask(robot.description.torso_frame, 1.0, POLES, FrameAxes.ORIENTATION)
    orientation.reference = FrameReference(np.zeros(3))
    with pytest.raises(InvalidInputError, match="no orientation"):
        orientation.rows(ctx)
    position = FrameTask(robot.description.torso_frame, 1.0, POLES, FrameAxes.POSITION)
    position.reference = FrameReference(
        orientation=QuaternionPoint(IDENTITY, np.zeros(4), np.zeros(4))
    )
    with pytest.raises(InvalidInputError, match="no position"):
        position.rows(ctx)


def test_the_com_wrench_task_asks_for_the_force_and_no_torque_at_rest(robot: RobotModel) -> None:
    at_rest(robot)
    task = ComWrenchTask(1.0, 0.1, 5.0)
    ctx = context(robot, sole_contacts(robot, WbcGains()))
    assert task.rows(ctx) is None  # no force set yet
    task.external_force = np.array([10.0, -5.0, 600.0])
    rows = task.rows(ctx)
    assert rows is not None
    np.testing.assert_array_equal(rows.d, [10.0, -5.0, 600.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(rows.weights, [1.0, 1.0, 1.0, 0.1, 0.1, 0.1])
    assert not rows.D[:, : robot.nv - 6].any()  # torques make no contact wrench
    assert task.rows(context(robot, ())) is None  # no contact: nothing to shape


def test_the_com_torque_damps_the_angular_momentum(robot: RobotModel) -> None:
    moving(robot)
    task = ComWrenchTask(1.0, 0.1, 5.0)
    task.external_force = np.zeros(3)
    rows = task.rows(context(robot, sole_contacts(robot, WbcGains())))
    assert rows is not None
    angular_momentum = robot.centroidal_matrix[3:] @ robot.v
    np.testing.assert_allclose(rows.d[3:], -5.0 * angular_momentum)  # (4.10)


def test_the_posture_task_at_its_reference_asks_for_nothing_and_pulls_back_otherwise(
    robot: RobotModel,
) -> None:
    at_rest(robot)
    ctx = context(robot, ())
    n_act = robot.nv - 6
    task = PostureTask(robot.reference_configuration[7:], 1.0, (-6.0, -6.0))
    rows = task.rows(ctx)
    joints = ctx.dynamics.multibody_acceleration[6:]
    np.testing.assert_allclose(rows.d + joints, 0.0, atol=1e-12)
    task.reference[0] += 0.1  # 0.1 rad ahead: q̈_des = 36 × 0.1 rad/s²
    rows = task.rows(ctx)
    expected = np.zeros(n_act)
    expected[0] = 3.6
    np.testing.assert_allclose(rows.d + joints, expected, atol=1e-12)


def test_a_contact_asks_its_sole_to_stay_at_rest(robot: RobotModel) -> None:
    moving(robot)
    contacts = sole_contacts(robot, WbcGains())
    ctx = context(robot, contacts)
    for contact in contacts:
        rows = contact.rows(ctx)
        a_des = desired_acceleration(robot, contact.frame, FrameAxes.POSE, rows, ctx)
        np.testing.assert_allclose(a_des, 0.0, atol=1e-9)
        assert rows.name == contact.name == contact.frame


def test_a_frame_reference_that_is_no_pose_is_refused_by_name(robot: RobotModel) -> None:
    at_rest(robot)
    wbc = standard_controller(robot)
    hold_standing(wbc)
    wbc.torso.reference = FrameReference(
        orientation=QuaternionPoint(np.array([1.0, 0.1, 0.0, 0.0]), np.zeros(4), np.zeros(4))
    )
    with pytest.raises(NotUnitQuaternionError, match=r"torso reference\.zeta"):
        wbc.controller.solve(tuple(wbc.controller.contacts))
    hold_standing(wbc)
    left = sole_frame_name(robot.description, "left")
    placement = robot.frame_placement(left)
    orientation = QuaternionPoint(
        from_rotation_matrix(placement.rotation), np.zeros(4), np.zeros(4)
    )
    wbc.feet[left].reference = FrameReference(np.array([0.0, np.nan, 0.0]), orientation=orientation)
    with pytest.raises(NonFiniteValueError, match="reference position"):
        wbc.controller.solve((sole_frame_name(robot.description, "right"),))
