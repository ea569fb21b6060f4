"""The world differs from the controller's model: ``[world]``, motors and ``[sensing]``."""

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from footfall.errors import InvalidInputError, ScenarioError
from footfall.robot import RobotModel, get_robot
from footfall.scenarios.registry import load_scenario
from footfall.scenarios.whole_body_walk import WholeBodyWalkScenario
from footfall.sim.mujoco_sim import MujocoRobot
from footfall.sim.mujoco_world import build_mujoco_model
from footfall.sim.sensing import Sensing, Sensor
from footfall.sim.signals import DelayLine, TorqueResponse
from footfall.sim.world import (
    NOMINAL,
    PAYLOAD_BODY,
    PAYLOAD_RADIUS,
    Payload,
    WorldDifference,
)


@pytest.fixture(scope="module")
def talos() -> tuple[RobotModel, mujoco.MjModel]:
    description = get_robot("talos")
    return RobotModel(description), build_mujoco_model(description, visuals=False)


def _world_model(world: WorldDifference) -> mujoco.MjModel:
    return build_mujoco_model(get_robot("talos"), visuals=False, world=world)


def test_a_nominal_world_is_the_model_built_without_one(talos) -> None:  # type: ignore[no-untyped-def]
    _, nominal = talos
    same = _world_model(WorldDifference(mass_scale=1.0))
    for field in ("body_mass", "body_inertia", "body_ipos", "dof_damping", "geom_friction"):
        np.testing.assert_array_equal(getattr(same, field), getattr(nominal, field))


def test_mass_scale_makes_the_world_heavier_than_the_controllers_model(talos) -> None:  # type: ignore[no-untyped-def]
    robot, nominal = talos
    heavier = _world_model(WorldDifference(mass_scale=1.1))
    assert heavier.body_mass.sum() == pytest.approx(1.1 * robot.total_mass, rel=1e-12)
    np.testing.assert_allclose(heavier.body_inertia, 1.1 * nominal.body_inertia, rtol=1e-9)
    np.testing.assert_allclose(heavier.body_ipos, nominal.body_ipos, atol=1e-12)  # CoMs stay


def test_a_body_scale_changes_that_body_alone(talos) -> None:  # type: ignore[no-untyped-def]
    _, nominal = talos
    scaled = _world_model(WorldDifference(body_mass_scales=(("torso_2_link", 2.0),)))
    torso = mujoco.mj_name2id(nominal, mujoco.mjtObj.mjOBJ_BODY, "torso_2_link")
    ratio = scaled.body_mass / np.where(nominal.body_mass > 0, nominal.body_mass, 1.0)
    assert ratio[torso] == pytest.approx(2.0)
    others = np.delete(np.arange(nominal.nbody), torso)
    np.testing.assert_array_equal(scaled.body_mass[others], nominal.body_mass[others])


def test_a_payload_is_a_body_of_its_mass_at_its_offset_on_the_torso(talos) -> None:  # type: ignore[no-untyped-def]
    robot, nominal = talos
    payload = Payload(10.0, offset=(0.05, 0.0, 0.1))
    loaded = _world_model(WorldDifference(payload=payload))
    body = mujoco.mj_name2id(loaded, mujoco.mjtObj.mjOBJ_BODY, PAYLOAD_BODY)
    assert body > 0
    parent = mujoco.mj_id2name(loaded, mujoco.mjtObj.mjOBJ_BODY, loaded.body_parentid[body])
    assert parent == robot.description.torso_frame
    assert loaded.body_mass[body] == pytest.approx(10.0)
    np.testing.assert_allclose(loaded.body_pos[body], [0.05, 0.0, 0.1])
    np.testing.assert_allclose(loaded.body_inertia[body], 0.4 * 10.0 * PAYLOAD_RADIUS**2)
    assert loaded.body_mass.sum() == pytest.approx(robot.total_mass + 10.0)
    assert loaded.nq == nominal.nq  # welded: no new joint
    # Posed in the reference posture, the payload sits at the offset in the torso frame.
    data = mujoco.MjData(loaded)
    mujoco.mj_forward(loaded, data)
    torso = loaded.body_parentid[body]
    expected = data.xpos[torso] + data.xmat[torso].reshape(3, 3) @ [0.05, 0.0, 0.1]
    np.testing.assert_allclose(data.xipos[body], expected, atol=1e-12)


def test_friction_and_softness_reach_every_contact_geom_and_only_those(talos) -> None:  # type: ignore[no-untyped-def]
    _, nominal = talos
    world = WorldDifference(
        friction=0.4, contact_solref=(0.01, 0.8), contact_solimp=(0.8, 0.9, 0.002, 0.5, 2.0)
    )
    slippery = _world_model(world)
    colliding = (slippery.geom_contype != 0) | (slippery.geom_conaffinity != 0)
    assert colliding.sum() >= 3  # the floor and two soles
    np.testing.assert_array_equal(slippery.geom_friction[colliding, 0], 0.4)
    np.testing.assert_array_equal(
        slippery.geom_friction[colliding, 1:], nominal.geom_friction[colliding, 1:]
    )
    np.testing.assert_allclose(slippery.geom_solref[colliding], [[0.01, 0.8]] * colliding.sum())
    solimp = np.array(world.contact_solimp)
    np.testing.assert_allclose(slippery.geom_solimp[colliding][:, :5], [solimp] * colliding.sum())
    np.testing.assert_array_equal(
        slippery.geom_friction[~colliding], nominal.geom_friction[~colliding]
    )


def test_joint_damping_friction_and_armature_reach_every_actuated_joint(talos) -> None:  # type: ignore[no-untyped-def]
    _, nominal = talos
    assert not nominal.dof_damping.any()
    assert not nominal.dof_frictionloss.any()
    world = WorldDifference(joint_damping=0.5, joint_friction=0.2, joint_armature=0.01)
    model = _world_model(world)
    np.testing.assert_array_equal(model.dof_damping[6:], 0.5)
    np.testing.assert_array_equal(model.dof_frictionloss[6:], 0.2)
    np.testing.assert_array_equal(model.dof_armature[6:], 0.01)
    assert not model.dof_damping[:6].any()  # the free joint is untouched


def test_the_robots_armature_is_simulated_and_the_worlds_adds_to_it() -> None:
    g1 = get_robot("g1")
    robot = RobotModel(g1)
    own = np.array([g1.armature[name] for name in robot.joint_names])
    nominal = build_mujoco_model(g1, visuals=False)
    np.testing.assert_array_equal(nominal.dof_armature[6:], own)  # MuJoCo's joint order
    heavier = build_mujoco_model(g1, visuals=False, world=WorldDifference(joint_armature=0.01))
    np.testing.assert_allclose(heavier.dof_armature[6:], own + 0.01, rtol=1e-15)
    assert not heavier.dof_armature[:6].any()


@pytest.mark.parametrize("delay_ticks", [0, 3])
def test_the_torque_response_is_the_first_order_laws_closed_form(delay_ticks: int) -> None:
    dt, time_constant = 1e-3, 0.02
    before, after = np.array([1.0, -2.0]), np.array([4.0, 0.5])
    motors = TorqueResponse(delay_ticks * dt, time_constant, dt)
    torques = [motors(before)] + [motors(after) for _ in range(60)]
    for k, torque in enumerate(torques):
        # T τ̇ = τ_cmd − τ from τ = before, the step reaching the motors d ticks late:
        # τ(t) = after + (before − after) e^(−t/T), t = (k − d) Δt.
        elapsed = max(k - delay_ticks, 0) * dt
        exact = after + (before - after) * math.exp(-elapsed / time_constant)
        np.testing.assert_allclose(torque, exact, rtol=1e-12, atol=1e-12)


def test_without_a_time_constant_the_motors_only_delay() -> None:
    motors = TorqueResponse(2e-3, 0.0, 1e-3)
    out = [float(motors(np.array([float(k)]))[0]) for k in range(6)]
    assert out == [0.0, 0.0, 0.0, 1.0, 2.0, 3.0]


def test_mujoco_receives_the_delayed_torques() -> None:
    description = get_robot("g1")
    robot = RobotModel(description)
    sim = MujocoRobot(description, robot, world=WorldDifference(torque_delay=2e-3))
    commands = [np.full(robot.nv - 6, float(k)) for k in range(5)]
    applied = []
    for command in commands:
        sim.step(command)
        applied.append(sim.data.ctrl.copy())
    for got, want in zip(applied, (0.0, 0.0, 0.0, 1.0, 2.0), strict=True):
        np.testing.assert_array_equal(got, want)  # two ticks late, from rest on the first


def test_latency_delays_the_measured_state_by_whole_ticks() -> None:
    sensor = Sensor(Sensing(latency=3e-3), 1e-3)
    assert sensor.latency_ticks == 3
    states = [(np.full(39, float(k)), np.full(38, -float(k))) for k in range(8)]
    measured = [sensor(q, v) for q, v in states]
    for k, (q, v) in enumerate(measured):
        source = max(k - 3, 0)
        np.testing.assert_array_equal(q, states[source][0])
        np.testing.assert_array_equal(v, states[source][1])
    with pytest.raises(InvalidInputError, match="whole number"):
        Sensor(Sensing(latency=1.5e-3), 1e-3)
    assert DelayLine[int](0)(7) == 7


def test_sensing_noise_has_the_standard_deviations_asked_for() -> None:
    sensing = Sensing(
        base_position=1e-3, base_velocity=1e-2, base_orientation=1e-3, joint_position=2e-3
    )
    sensor = Sensor(sensing, 1e-3)
    q = np.zeros(12)
    q[3:7] = Rotation.from_euler("z", 0.3).as_quat()
    v = np.zeros(11)
    samples = [sensor(q, v) for _ in range(4000)]
    position = np.array([s[0][:3] for s in samples])
    velocity = np.array([s[1][:6] for s in samples])
    joints = np.array([s[0][7:] for s in samples])
    turn = np.array(
        [
            (Rotation.from_quat(q[3:7]).inv() * Rotation.from_quat(s[0][3:7])).as_rotvec()
            for s in samples
        ]
    )
    # 4000 samples: a sample standard deviation within 6 % (5 standard errors of 1.1 %).
    for values, sigma in ((position, 1e-3), (velocity, 1e-2), (turn, 1e-3), (joints, 2e-3)):
        np.testing.assert_allclose(values.std(axis=0), sigma, rtol=0.06)
        np.testing.assert_allclose(values.mean(axis=0), 0.0, atol=5 * sigma / math.sqrt(4000))
    assert np.array_equal([s[1][6:] for s in samples], np.zeros((4000, 5)))  # not asked for


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ("[world]\nmas_scale = 1.1\n", "unknown key 'world.mas_scale'"),
        ("[world]\nmass_scale = -1.0\n", "mass scale 'mass_scale' must be positive"),
        ("[world]\nfriction = 0.0\n", "friction must be positive"),
        ("[world]\njoint_damping = -1.0\n", "joint_damping must be >= 0"),
        ("[world]\ntorque_delay_ms = 1.5\n", "whole number of 1 ms ticks"),
        ("[world.payload]\nmass = 5.0\nbody = 'nope'\n", "no body 'nope' on talos for the payload"),
        ("[world.payload]\nmass = -5.0\n", "payload's mass must be positive"),
        ("[world.payload]\nmass = 5.0\nofset = [0, 0, 0]\n", "unknown key 'world.payload.ofset'"),
        ("[world.body_mass_scale]\nnope = 1.1\n", "no body 'nope' on talos to scale"),
        ("[world]\ncontact_solimp = [0.9, 0.95]\n", "'world.contact_solimp' must be a list of 5"),
        ("[sensing]\nlatency_ms = 0.5\n", "whole number of 1 ms ticks"),
        ("[sensing]\nbase_orientation_noise = -0.1\n", "'sensing.base_orientation_noise'"),
    ],
)
def test_bad_world_and_sensing_tables_are_refused_by_name(
    tmp_path: Path, extra: str, message: str
) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(f'base = "walk"\n{extra}')
    with pytest.raises(ScenarioError, match=message):
        load_scenario(path, "talos")


def test_the_scenarios_of_the_world_table_load_for_both_robots() -> None:
    payload = {"talos": 10.0, "g1": 4.0}
    for robot in ("talos", "g1"):
        walk = WholeBodyWalkScenario.from_file("walk", robot)
        loaded = {
            name: WholeBodyWalkScenario.from_file(name, robot)
            for name in (
                "walk-model-error",
                "walk-model-error-lighter",
                "walk-payload",
                "walk-slippery",
                "walk-latency",
            )
        }
        for scenario in loaded.values():
            np.testing.assert_array_equal(  # `walk`, its plan included
                [f.position for f in scenario.footsteps], [f.position for f in walk.footsteps]
            )
            assert scenario.parameters == walk.parameters
        assert loaded["walk-model-error"].settings.world == WorldDifference(mass_scale=1.1)
        assert loaded["walk-model-error-lighter"].settings.world == WorldDifference(mass_scale=0.9)
        # [robots.NAME.world.payload] sets the mass; the file's offset stays.
        assert loaded["walk-payload"].settings.world.payload == Payload(
            payload[robot], None, (0.0, 0.0, 0.1)
        )
        assert loaded["walk-slippery"].settings.world == WorldDifference(friction=0.4)
        assert loaded["walk-latency"].settings.sensing == Sensing(1e-3, 1e-2, 0, 1e-3, latency=2e-3)
        assert walk.settings.world == NOMINAL
        # The run's header says what differs, and only then.
        assert "world" not in walk.summary()
        assert "sensing" not in walk.summary()
        torso = get_robot(robot).torso_frame
        assert f"; world: {payload[robot]:g} kg on {torso}" in loaded["walk-payload"].summary()
        assert "; sensing: 2 ms late" in loaded["walk-latency"].summary()


def test_the_observer_finds_an_unmodelled_payloads_weight(tmp_path: Path) -> None:
    # Standing in the first second of walk-payload on G1: the 4 kg payload pulls with
    # 39.2 N that the controller's model lacks; the disturbance observer (5.68)-(5.86)
    # estimates it as an external force.
    scenario = load_scenario("walk-payload", "g1").with_duration(1.0)
    result = scenario.run()
    assert result.metrics["fell"] is False
    estimate = result.log["force_estimate"][-1]
    assert estimate[2] == pytest.approx(-4.0 * 9.81, rel=0.1)
    assert np.abs(estimate[:2]).max() < 5.0


def test_talos_walks_at_its_height_in_a_world_ten_percent_heavier() -> None:
    # The first 2.5 s of walk-model-error: with F̂ only in F_ext,des the QP's model
    # accelerated up to make the extra force, the CoM rose 4 cm by 2 s, the hips and arms
    # hit their torque limits and Talos fell at 5.9 s. With F̂ in the QP's equations of
    # motion the joints carry the missing weight and the CoM stays at its height.
    result = load_scenario("walk-model-error", "talos").with_duration(2.5).run()
    assert result.metrics["fell"] is False
    assert result.metrics["dcm_error_rms_m"] < 0.015
    height = result.log["com"][:, 2]
    assert np.abs(height - height[0]).max() < 0.015


def test_a_robot_stands_with_slow_damped_motors_and_a_late_noisy_state(tmp_path: Path) -> None:
    path = tmp_path / "sluggish.toml"
    path.write_text(
        'base = "stand-push"\nduration = 1.0\nperturbation = []\n'
        "[world]\njoint_damping = 0.5\njoint_friction = 0.1\njoint_armature = 0.01\n"
        "torque_delay_ms = 1\ntorque_time_constant_ms = 5\n"
        "[sensing]\nlatency_ms = 2\nbase_position_noise = 0.001\nbase_velocity_noise = 0.01\n"
    )
    result = load_scenario(path, "g1").run()
    assert result.metrics["fell"] is False
    # The log is the true state: the CoM moves smoothly (second difference per 1 ms tick
    # ~1e-6 m standing; the measured one would jump by the 1 mm noise).
    assert np.abs(np.diff(result.log["com"], n=2, axis=0)).max() < 1e-4


def test_torque_limits_false_lifts_the_controllers_and_the_motors_limits(tmp_path: Path) -> None:
    path = tmp_path / "unlimited.toml"
    path.write_text('base = "walk"\n[wbc]\ntorque_limits = false\n')
    scenario = WholeBodyWalkScenario.from_file(path, "talos")
    assert not scenario.settings.wbc_gains.torque_limits
    assert not scenario.settings.world.motor_limits
    assert "motors without torque limits" in scenario.summary()
    limited, free = (
        build_mujoco_model(get_robot("talos"), visuals=False, world=world)
        for world in (NOMINAL, scenario.settings.world)
    )
    assert limited.actuator_ctrllimited.all()
    assert not free.actuator_ctrllimited.any()
    # What reaches the joints: three times each effort limit, clamped only by the limited
    # motors (MuJoCo's URDF import also limits a joint's actuator force; that must go too).
    effort = limited.actuator_ctrlrange[:, 1]
    for model, expected in ((limited, effort), (free, 3.0 * effort)):
        data = mujoco.MjData(model)
        data.ctrl[:] = 3.0 * effort
        mujoco.mj_forward(model, data)
        dofs = model.jnt_dofadr[model.actuator_trnid[:, 0]]
        np.testing.assert_allclose(data.qfrc_actuator[dofs], expected)
    path.write_text('base = "walk"\n[wbc]\ntorque_limits = "no"\n')
    with pytest.raises(ScenarioError, match="torque_limits"):
        WholeBodyWalkScenario.from_file(path, "talos")
