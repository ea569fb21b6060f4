from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from footfall.errors import InvalidInputError, RobotModelError
from footfall.robot.description import G1, ROBOTS, TALOS
from footfall.robot.model import RobotModel

FRAMES = {
    "talos": ("footfall_left_sole", "torso_2_link"),
    "g1": ("footfall_right_sole", "torso_link"),
    "romeo": ("footfall_left_sole", "torso"),
}


@pytest.fixture(scope="module", params=sorted(FRAMES))
def robot(request: pytest.FixtureRequest) -> RobotModel:
    return RobotModel(ROBOTS[request.param])


def state(robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(5)
    q = robot.reference_configuration.copy()
    q[7:] += rng.uniform(-0.2, 0.2, robot.nq - 7)
    q[3:7] = pin.Quaternion(np.array([0.1, -0.2, 0.3, 0.9])).normalized().coeffs()
    return q, rng.normal(size=robot.nv)


def hybrid_velocity(
    robot: RobotModel, q: np.ndarray, dq: np.ndarray, name: str, h: float
) -> np.ndarray:
    """Finite difference of the frame pose along q ⊕ dq·t: [ṗ world, ω world]."""
    before = robot.model.createData()
    after = robot.model.createData()
    frame = robot.frame_id(name)
    pin.framesForwardKinematics(robot.model, before, pin.integrate(robot.model, q, -h * dq))
    pin.framesForwardKinematics(robot.model, after, pin.integrate(robot.model, q, h * dq))
    p0, p1 = before.oMf[frame], after.oMf[frame]
    linear = (p1.translation - p0.translation) / (2 * h)
    angular = pin.log3(p1.rotation @ p0.rotation.T) / (2 * h)  # world-frame rotation vector
    return np.concatenate((linear, angular))


def test_frame_jacobians_match_finite_differences_on_the_manifold(robot: RobotModel) -> None:
    q, v = state(robot)
    robot.update(q, v)
    for name in FRAMES[robot.description.name]:
        J = robot.frame_jacobian(name)
        for k in (0, 3, 5, 6, robot.nv - 1):  # base and joint directions
            direction = np.zeros(robot.nv)
            direction[k] = 1.0
            np.testing.assert_allclose(
                J[:, k], hybrid_velocity(robot, q, direction, name, 1e-6), atol=1e-6
            )


def test_frame_drift_is_the_time_derivative_of_J_v(robot: RobotModel) -> None:
    # Along q(t) = q ⊕ v t (constant v, so q̈ = 0) the frame velocity J(q(t)) v changes at J̇v.
    q, v = state(robot)
    h = 1e-6
    name = FRAMES[robot.description.name][0]
    velocities = []
    for t in (-h, h):
        robot.update(pin.integrate(robot.model, q, t * v), v)
        velocities.append(robot.frame_jacobian(name) @ v)
    robot.update(q, v)
    np.testing.assert_allclose(
        robot.frame_drift(name), (velocities[1] - velocities[0]) / (2 * h), atol=1e-5
    )


def test_com_jacobian_and_centroidal_momentum(robot: RobotModel) -> None:
    q, v = state(robot)
    h = 1e-6
    coms = []
    for t in (-h, h):
        robot.update(pin.integrate(robot.model, q, t * v), v)
        coms.append(robot.com.copy())
    robot.update(q, v)
    np.testing.assert_allclose(robot.com_jacobian @ v, (coms[1] - coms[0]) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(robot.com_velocity, robot.com_jacobian @ v, atol=1e-12)
    # The linear centroidal momentum is m ċ.
    np.testing.assert_allclose(
        (robot.centroidal_matrix @ v)[:3], robot.total_mass * robot.com_velocity, atol=1e-9
    )
    # Its drift is the momentum rate at q̈ = 0: m × (CoM acceleration at q̈ = 0).
    accelerations = []
    for t in (-h, h):
        robot.update(pin.integrate(robot.model, q, t * v), v)
        accelerations.append(robot.centroidal_matrix @ v)
    robot.update(q, v)
    np.testing.assert_allclose(
        robot.centroidal_drift, (accelerations[1] - accelerations[0]) / (2 * h), atol=1e-4
    )


def test_mass_matrix_is_symmetric_positive_definite_and_h_is_gravity_at_rest(
    robot: RobotModel,
) -> None:
    q, _ = state(robot)
    robot.update(q, np.zeros(robot.nv))
    M = robot.mass_matrix
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M)[0] > 0
    assert M[0, 0] == pytest.approx(robot.total_mass)
    # At rest h is gravity: its base-force part is m g expressed in the base frame.
    R = pin.Quaternion(q[3:7]).toRotationMatrix()
    np.testing.assert_allclose(
        R @ robot.nonlinear_effects[:3], [0, 0, robot.total_mass * 9.81], rtol=1e-12, atol=1e-9
    )


def test_the_armature_adds_its_inertias_to_the_mass_matrix_diagonal() -> None:
    with_motors = RobotModel(G1)
    links_only = RobotModel(replace(G1, armature={}))
    q, v = state(with_motors)
    with_motors.update(q, v)
    links_only.update(q, v)
    armature = np.zeros(with_motors.nv)
    for joint, inertia in G1.armature.items():
        armature[6 + with_motors.joint_index(joint)] = inertia
    assert armature[6:].min() > 0.0  # every G1 joint has its motor
    # The kinetic energy ½ vᵀ M v gains ½ Σ a_i v_i², and nothing else changes.
    np.testing.assert_allclose(
        with_motors.mass_matrix - links_only.mass_matrix, np.diag(armature), atol=1e-12
    )
    np.testing.assert_allclose(with_motors.nonlinear_effects, links_only.nonlinear_effects)
    for name in ("ankle", "root_joint"):  # no joint, the floating base
        with pytest.raises(RobotModelError, match=f"no one-axis joint '{name}' for its armature"):
            RobotModel(replace(G1, armature={name: 0.01}))


def test_inverse_mass_matrix_inverts_the_mass_matrix(robot: RobotModel) -> None:
    q, v = state(robot)
    robot.update(q, v)
    inverse = robot.inverse_mass_matrix
    np.testing.assert_array_equal(inverse, inverse.T)
    np.testing.assert_allclose(inverse @ robot.mass_matrix, np.eye(robot.nv), atol=1e-9)


def test_leg_joints_are_the_six_between_the_base_and_each_sole(robot: RobotModel) -> None:
    legs = robot.leg_joints()
    names = [n for n, leg in zip(robot.joint_names, legs, strict=True) if leg]
    assert len(names) == 12
    words = ("leg", "hip", "knee", "ankle")
    assert all(any(w in n.lower() for w in words) for n in names)
    others = [n for n, leg in zip(robot.joint_names, legs, strict=True) if not leg]
    assert not any(any(w in n.lower() for w in words) for n in others)


def test_sole_corners_move_inwards_by_the_margin() -> None:
    sole = TALOS.sole
    inner = np.array(sole.corners(0.02))
    outer = np.array(sole.corners())
    np.testing.assert_allclose(np.abs(outer[:, :2]) - np.abs(inner[:, :2]), 0.02, atol=1e-15)
    for bad in (-0.01, sole.half_width):
        with pytest.raises(InvalidInputError, match="sole margin"):
            sole.corners(bad)


def test_the_compiled_model_agrees_with_pinocchios_bindings(robot: RobotModel) -> None:
    """Every result of an update against Pinocchio's Python bindings on the same model."""
    q, v = state(robot)
    robot.update(q, v)
    model, data = robot.model, robot.model.createData()
    pin.computeAllTerms(model, data, q, v)
    pin.updateFramePlacements(model, data)
    expected = {
        "mass_matrix": np.triu(data.M) + np.triu(data.M, 1).T,
        "inverse_mass_matrix": pin.computeMinverse(model, data, q),
        "nonlinear_effects": data.nle,
        "com": data.com[0],
        "com_velocity": data.vcom[0],
        "com_jacobian": data.Jcom,
        "centroidal_matrix": data.Ag,
        "centroidal_drift": data.dAg @ v,
    }
    # Relative as well: M⁻¹ reaches 1e3 (Romeo's light wrists), and the two builds round
    # differently (the core's fused multiply-adds).
    for name, value in expected.items():
        np.testing.assert_allclose(
            getattr(robot, name), value, rtol=1e-11, atol=1e-10, err_msg=name
        )
    hybrid = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for name in FRAMES[robot.description.name]:
        frame = robot.frame_id(name)
        placement = robot.frame_placement(name)
        np.testing.assert_allclose(placement.homogeneous, data.oMf[frame].homogeneous, atol=1e-12)
        jacobian = pin.getFrameJacobian(model, data, frame, hybrid)
        np.testing.assert_allclose(robot.frame_jacobian(name), jacobian, atol=1e-12)
        drift = pin.getFrameClassicalAcceleration(model, data, frame, hybrid).vector
        np.testing.assert_allclose(robot.frame_drift(name), drift, atol=1e-10)


def test_the_results_of_one_update_are_read_only_and_left_by_the_next() -> None:
    robot = RobotModel(G1)
    q, v = state(robot)
    robot.update(q, v)
    mass_matrix, jacobian = robot.mass_matrix, robot.frame_jacobian("footfall_left_sole")
    assert not mass_matrix.flags.writeable
    assert not jacobian.flags.writeable
    before = mass_matrix.copy(), jacobian.copy()
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    np.testing.assert_array_equal(mass_matrix, before[0])
    np.testing.assert_array_equal(jacobian, before[1])
    assert not np.allclose(robot.frame_jacobian("footfall_left_sole"), before[1])


def test_a_joint_the_compiled_model_lacks_is_refused_by_name() -> None:
    from footfall.robot.model import compiled_dynamics

    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    model.appendBodyToJoint(joint, pin.Inertia.Random(), pin.SE3.Identity())
    with pytest.raises(InvalidInputError, match="ball is a JointModelSpherical"):
        compiled_dynamics(model)
