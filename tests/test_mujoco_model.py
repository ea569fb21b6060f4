import mujoco
import numpy as np
import pinocchio as pin
import pytest

from footfall.errors import NonFiniteValueError, RobotModelError, UnknownRobotError
from footfall.robot.description import G1, ROBOTS, TALOS, FootDescription, get_robot
from footfall.robot.model import RobotModel
from footfall.sim.bridge import StateBridge
from footfall.sim.mujoco_world import VISUAL_GROUP, build_mujoco_model
from footfall.sim.world import set_joint_damping


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def pair(request: pytest.FixtureRequest) -> tuple[RobotModel, mujoco.MjModel, StateBridge]:
    description = ROBOTS[request.param]
    robot = RobotModel(description)
    mj_model = build_mujoco_model(description)
    return robot, mj_model, StateBridge(robot.model, mj_model)


def random_state(robot: RobotModel, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    m = robot.model
    q = pin.randomConfiguration(
        m, np.maximum(m.lowerPositionLimit, -3.0), np.minimum(m.upperPositionLimit, 3.0)
    )
    q[:3] = rng.normal(size=3)
    q[3:7] = pin.Quaternion(rng.normal(size=4)).normalized().coeffs()
    return q, rng.normal(size=m.nv)


def test_total_mass_and_com_agree(pair) -> None:  # type: ignore[no-untyped-def]
    robot, mj_model, bridge = pair
    assert mj_model.body_mass.sum() == pytest.approx(robot.total_mass, rel=1e-9)
    assert robot.total_mass == pytest.approx(
        {"talos": 90.272192, "g1": 33.341142, "romeo": 40.52937}[robot.description.name],
        rel=1e-6,
    )
    rng = np.random.default_rng(0)
    data = mujoco.MjData(mj_model)
    for _ in range(5):
        q, v = random_state(robot, rng)
        robot.update(q, v)
        data.qpos[:], data.qvel[:] = bridge.to_mujoco(q, v)
        mujoco.mj_forward(mj_model, data)
        np.testing.assert_allclose(data.subtree_com[0], robot.com, rtol=1e-6, atol=1e-9)


def test_mass_matrices_agree_at_random_configurations(pair) -> None:  # type: ignore[no-untyped-def]
    robot, mj_model, bridge = pair
    rng = np.random.default_rng(1)
    data = mujoco.MjData(mj_model)
    M_mj = np.zeros((mj_model.nv, mj_model.nv))
    for _ in range(5):
        q, v = random_state(robot, rng)
        robot.update(q, v)
        data.qpos[:], data.qvel[:] = bridge.to_mujoco(q, v)
        mujoco.mj_forward(mj_model, data)
        mujoco.mj_fullM(mj_model, data, M_mj)
        T = bridge.velocity_map(q)  # qvel = T v, so M_pin = Tᵀ M_mj T
        M_pin = robot.mass_matrix
        error = np.abs(T.T @ M_mj @ T - M_pin).max() / np.abs(M_pin).max()
        assert error < 1e-6


def test_state_conversion_round_trips_both_ways(pair) -> None:  # type: ignore[no-untyped-def]
    robot, mj_model, bridge = pair
    rng = np.random.default_rng(2)
    for _ in range(5):
        q, v = random_state(robot, rng)
        q2, v2 = bridge.to_pinocchio(*bridge.to_mujoco(q, v))
        np.testing.assert_allclose(q2, q, atol=1e-15)
        np.testing.assert_allclose(v2, v, atol=1e-14)
        qm = np.empty(mj_model.nq)
        qm[:] = bridge.to_mujoco(q, v)[0]
        vm = rng.normal(size=mj_model.nv)
        np.testing.assert_allclose(
            bridge.to_mujoco(*bridge.to_pinocchio(qm, vm))[1], vm, atol=1e-14
        )


def test_velocity_frames_agree_by_integration(pair) -> None:  # type: ignore[no-untyped-def]
    # Integrating the same motion in both models for a short time ends at the same state.
    robot, mj_model, bridge = pair
    rng = np.random.default_rng(3)
    q, v = random_state(robot, rng)
    dt = 1e-4
    q_pin = pin.integrate(robot.model, q, v * dt)
    qpos, qvel = bridge.to_mujoco(q, v)
    mujoco.mj_integratePos(mj_model, qpos, qvel, dt)
    np.testing.assert_allclose(bridge.to_pinocchio(qpos, qvel)[0], q_pin, atol=1e-12)


def test_actuators_carry_the_urdf_effort_limits(pair) -> None:  # type: ignore[no-untyped-def]
    robot, mj_model, bridge = pair
    tau = np.arange(1.0, robot.nv - 5)
    controls = bridge.torques_to_controls(tau)
    for k in range(mj_model.nu):
        dof = mj_model.jnt_dofadr[mj_model.actuator_trnid[k, 0]]
        name = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, mj_model.actuator_trnid[k, 0])
        joint = robot.model.getJointId(name)
        assert controls[k] == tau[robot.model.idx_vs[joint] - 6]
        assert mj_model.actuator_ctrlrange[k, 1] == pytest.approx(
            robot.torque_limits[robot.model.idx_vs[joint] - 6]
        )
        assert dof >= 6
    assert mj_model.opt.timestep <= 1e-3


def test_reference_posture_stands_on_the_floor_with_bent_knees(pair) -> None:  # type: ignore[no-untyped-def]
    robot, _, _ = pair
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    for side in ("left", "right"):
        sole = robot.frame_placement(f"footfall_{side}_sole")
        assert sole.translation[2] == pytest.approx(0.0, abs=1e-9)
    knee = {"talos": "leg_left_4_joint", "g1": "left_knee_joint", "romeo": "LKneePitch"}[
        robot.description.name
    ]
    assert robot.reference_configuration[robot.model.idx_qs[robot.model.getJointId(knee)]] > 0.3


def test_bad_robot_input_raises_named_errors() -> None:
    with pytest.raises(UnknownRobotError, match="footfall knows g1, romeo, talos"):
        get_robot("atlas")
    from dataclasses import replace

    broken = replace(TALOS, left_foot=FootDescription("no_such_link"))
    with pytest.raises(RobotModelError, match="no frame 'no_such_link'"):
        RobotModel(broken)
    with pytest.raises(RobotModelError, match="no MuJoCo joint 'knee' for the armature"):
        build_mujoco_model(replace(G1, armature={"knee": 0.01}), visuals=False)
    robot = RobotModel(G1)
    with pytest.raises(NonFiniteValueError):
        robot.update(np.full(robot.nq, np.nan), np.zeros(robot.nv))


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_an_impulse_changes_the_linear_momentum_by_itself(name: str) -> None:
    from footfall.sim.mujoco_sim import MujocoRobot

    robot = RobotModel(ROBOTS[name])
    sim = MujocoRobot(ROBOTS[name], robot)
    q, v = random_state(robot, np.random.default_rng(5))
    q[2] = 5.0  # in the air: no contact takes part
    sim.reset(q, v)

    data = robot.model.createData()

    def momentum() -> np.ndarray:  # Pinocchio's centroidal linear momentum [N s]
        qq, vv = sim.state()
        return np.array(pin.computeCentroidalMomentum(robot.model, data, qq, vv).linear)

    before = momentum()
    impulse = np.array([12.0, -7.0, 3.0])
    sim.impulse(sim.root_body, impulse)
    np.testing.assert_allclose(momentum() - before, impulse, atol=1e-9)


def test_a_diverged_simulation_raises_instead_of_resetting() -> None:
    from footfall.errors import SimulationDivergedError
    from footfall.sim.mujoco_sim import MujocoRobot

    robot = RobotModel(G1)
    sim = MujocoRobot(G1, robot)
    sim.data.qvel[:] = np.nan  # what an exploding controller leaves behind
    with pytest.raises(SimulationDivergedError):
        sim.step(np.zeros(robot.nv - 6))


def test_the_visual_meshes_change_nothing_in_the_physics() -> None:
    # Talos falling from its reference posture with no torque, its soles hitting the
    # floor: the same states, bit for bit, with and without the display geoms.
    robot = RobotModel(TALOS)
    states = []
    for visuals in (False, True):
        mj_model = build_mujoco_model(TALOS, visuals=visuals)
        data = mujoco.MjData(mj_model)
        data.qpos[:] = StateBridge(robot.model, mj_model).to_mujoco(
            robot.reference_configuration, np.zeros(robot.nv)
        )[0]
        data.qpos[2] += 0.05
        for _ in range(300):
            mujoco.mj_step(mj_model, data)
        states.append((data.qpos.copy(), data.qvel.copy(), data.ncon))
        shown = mj_model.geom_group == VISUAL_GROUP
        assert not np.any(mj_model.geom_contype[shown] | mj_model.geom_conaffinity[shown])
        assert (mj_model.nmesh > 0) == visuals
    (q0, v0, n0), (q1, v1, n1) = states
    assert n0 == n1 > 0
    np.testing.assert_array_equal(q0, q1)
    np.testing.assert_array_equal(v0, v1)


@pytest.mark.parametrize("damping", [0.5, np.array([0.5, 0.1, 0.0])])
@pytest.mark.parametrize("wanted", [0.0, 0.3])
def test_joint_damping_is_set_as_a_number_or_a_polynomial(
    damping: float | np.ndarray, wanted: float
) -> None:
    class Joint:  # MuJoCo < 4: a number; 4: a polynomial's coefficients
        def __init__(self) -> None:
            self.damping = damping

    joint = Joint()
    set_joint_damping(joint, wanted)
    assert type(joint.damping) is type(damping)
    linear = joint.damping if isinstance(joint.damping, float) else joint.damping[0]
    assert linear == wanted
    assert not np.any(np.atleast_1d(joint.damping)[1:])  # no higher terms
