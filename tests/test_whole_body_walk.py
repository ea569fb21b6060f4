"""Whole-body DCM walking in MuJoCo, a few steps per robot (the CI share of `walk`)."""

import math
from pathlib import Path

import numpy as np
import pytest

from footfall import api
from footfall.centroidal import ComState
from footfall.errors import ScenarioError
from footfall.robot import TALOS, RobotModel, get_robot
from footfall.scenarios.push_envelope import directions, survives
from footfall.scenarios.registry import load_scenario
from footfall.scenarios.whole_body_walk import SOLE_GAP, WholeBodyWalkScenario, stance_slip
from footfall.sim import Push
from tests.test_footsteps import sole_distance

SHORT_WALK = """
kind = "whole-body-walk"
name = "short-walk"
robot = "talos"

[terrain]
type = "flat"

[plan]
type = "straight"
steps = 3
step_length = 0.3
step_duration = 0.6

[gait]
type = "finite_foot"
double_support_duration = 0.2
heel_offset = 0.03
toe_offset = 0.04
final_duration = 0.5

[robots.g1.plan]
step_length = 0.2
"""


@pytest.mark.parametrize("robot", ["talos", "g1"])
def test_walks_a_few_steps_within_the_acceptance_bounds(robot: str, tmp_path: Path) -> None:
    path = tmp_path / "short.toml"
    path.write_text(SHORT_WALK)
    scenario = WholeBodyWalkScenario.from_file(path, robot)
    assert scenario.footsteps[2].position[0] - scenario.footsteps[1].position[0] == (
        pytest.approx(0.3 if robot == "talos" else 0.2)
    )
    result = scenario.run()
    metrics = result.metrics
    assert metrics["fell"] is False
    assert metrics["steps_taken"] == 3  # and the closing one
    # The upper body's torque ratios, by joint name (both robots name leg joints so).
    model = RobotModel(get_robot(robot))
    upper = np.array(
        [
            "leg" not in name and "hip" not in name and "knee" not in name and "ankle" not in name
            for name in model.joint_names
        ]
    )
    ratio = np.abs(result.log["joint_torques"][:, upper]) / model.torque_limits[upper]
    assert metrics["max_upper_body_torque_ratio"] == pytest.approx(ratio.max())
    assert metrics["upper_body_torque_limited_share"] == pytest.approx(
        np.mean(ratio.max(axis=1) >= 0.99)
    )
    assert metrics["dcm_error_rms_m"] < 0.02
    assert metrics["foothold_error_max_m"] < 0.02
    assert metrics["max_torque_ratio"] <= 1.0 + 1e-9
    assert metrics["qp_failures"] == 0
    # Standing soles stay put within issue 14's bounds on μ ≥ 0.6, 5 mm and 2° (with
    # MuJoCo's default soft friction G1's slid 10 mm and turned 4° in each single support).
    assert metrics["stance_slip_max_m"] < 0.005
    assert metrics["stance_twist_max_deg"] < 2.0


@pytest.mark.parametrize("robot", ["talos", "g1"])
def test_on_slippery_ground_a_pyramid_inside_the_grounds_cone_keeps_the_soles(
    robot: str, tmp_path: Path
) -> None:
    # μ = 0.3, lower than walk-slippery's 0.4, the controller's pyramid 0.7 × 0.3 as
    # walk-slippery's rule says; issue 14's bounds on μ = 0.4 are 15 mm and 5°.
    path = tmp_path / "icy.toml"
    path.write_text(SHORT_WALK + "\n[world]\nfriction = 0.3\n[wbc]\nfriction = 0.21\n")
    metrics = WholeBodyWalkScenario.from_file(path, robot).run().metrics
    assert metrics["fell"] is False
    assert metrics["stance_slip_max_m"] < 0.015
    assert metrics["stance_twist_max_deg"] < 5.0


@pytest.mark.parametrize("phase", ["mid-single", "late-single"])
def test_g1_pushed_back_at_issue_14s_bar_keeps_walking(phase: str) -> None:
    # Issue 14's bar backwards: 60 % of the 16.7 N s G1 survived 0.3 s into a step in an
    # earlier release. These two cells need both of G1's description's fixes (README, "Why
    # G1 fell backwards"):
    # without its motors' inertia (armature) it falls in late single support, without the
    # 5 mm sole margin in mid single support.
    walk = WholeBodyWalkScenario.from_file("walk-push", "g1")
    alone = walk.perturbed((), walk.duration)  # without the file's own pushes
    push_time = walk.push_moments(None, (phase,))[phase]
    bar = 1.0005 * 0.6 * 16.7 / walk.settings.mass  # [m/s]
    assert survives(alone, Push(push_time, bar * directions()["back"]), 3.0)


def test_with_sensing_noise_the_controller_walks_and_the_log_stays_true(tmp_path: Path) -> None:
    path = tmp_path / "noisy.toml"
    path.write_text(
        SHORT_WALK + "\n[sensing]\nbase_position_noise = 0.002\nbase_velocity_noise = 0.02\n"
    )
    result = WholeBodyWalkScenario.from_file(path, "talos").run()
    assert result.metrics["fell"] is False
    # Measured from the true state: the DCM law feeds the noise back (b × 0.02 m/s is 6 mm
    # on the measured DCM), which roughly triples the noiseless 1 cm.
    assert result.metrics["dcm_error_rms_m"] < 0.05
    # The true CoM moves smoothly: its second difference per 1 ms tick is about a dt²
    # (~1e-5 m); a log of the measured CoM would jump by the 2 mm noise.
    jerkiness = np.abs(np.diff(result.log["com"], n=2, axis=0)).max()
    assert jerkiness < 1e-4


@pytest.mark.parametrize(("robot", "least_speed"), [("talos", 0.8), ("g1", 0.6)])
def test_walk_fast_walks_issue_14s_speed_with_the_upper_body_off_its_torque_limits(
    robot: str, least_speed: float
) -> None:
    scenario = api.load(
        "walk-fast", robot, {"plan.steps": 4, "gait.final_duration": 0.5, "settle_time": 0.5}
    ).experiment
    assert isinstance(scenario, WholeBodyWalkScenario)
    step = scenario.footsteps[3]
    planned_speed = (step.position[0] - scenario.footsteps[2].position[0]) / (
        step.touchdown_time - scenario.footsteps[2].touchdown_time
    )
    assert planned_speed >= least_speed - 1e-9
    # Walked lower than it stands, from the standing height (the plan blends down).
    standing = RobotModel(get_robot(robot)).com[2]
    assert scenario.parameters.dz_vrp < standing
    assert scenario.parameters.initial_dz_vrp == pytest.approx(standing)
    metrics = scenario.run().metrics
    assert metrics["fell"] is False
    assert metrics["steps_taken"] == 4
    # Four steps: the middle half of the walk still holds some of the speeding up.
    assert metrics["speed_mps"] > 0.95 * planned_speed
    assert metrics["upper_body_torque_limited_share"] == 0.0
    assert metrics["stance_slip_max_m"] < 0.005
    assert metrics["stance_twist_max_deg"] < 2.0
    assert metrics["dcm_error_rms_m"] < 0.02


def test_a_com_lowering_outside_the_legs_is_refused_by_name(tmp_path: Path) -> None:
    path = tmp_path / "low.toml"
    for lowering in (-0.05, 2.0):
        path.write_text(SHORT_WALK + f"\n[control]\ncom_lowering = {lowering}\n")
        with pytest.raises(ScenarioError, match=r"control\.com_lowering"):
            WholeBodyWalkScenario.from_file(path)


def test_the_swing_acceleration_bound_reaches_the_swing_goals_and_bad_ones_are_refused(
    tmp_path: Path,
) -> None:
    path = tmp_path / "bound.toml"
    path.write_text(SHORT_WALK + "\n[control]\nswing_acceleration = 7.5\n")
    scenario = WholeBodyWalkScenario.from_file(path)
    robot = RobotModel(get_robot(scenario.robot))
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    adapter = scenario.embedding(robot, "daqp").reduced
    mid_swing = scenario.footsteps[2].touchdown_time - 0.1  # [s]
    command = adapter.update(mid_swing, ComState(robot.com, np.zeros(3)), None)
    assert command.swing  # a foot swings
    assert all(goal.max_acceleration == 7.5 for goal in command.swing.values())  # [m/s²]
    for value in (-1.0, "inf", "nan"):
        path.write_text(SHORT_WALK + f"\n[control]\nswing_acceleration = {value}\n")
        with pytest.raises(ScenarioError, match=r"control\.swing_acceleration"):
            WholeBodyWalkScenario.from_file(path)


def test_walk_turns_footsteps_keep_talos_soles_a_centimetre_apart() -> None:
    # Turning on the spot by 22.5° a step at the 17 cm stance width, consecutive soles
    # overlapped by up to 1.1 cm; in MuJoCo the lifting foot dragged the standing one.
    scenario = load_scenario("walk-turn", "talos")
    assert isinstance(scenario, WholeBodyWalkScenario)
    footsteps = scenario.footsteps
    gaps = [sole_distance(footsteps[i], footsteps[i - 1]) for i in range(2, len(footsteps))]
    assert min(gaps) >= SOLE_GAP - 1e-3  # the sampling's resolution


def test_the_builtin_walk_loads_for_both_robots() -> None:
    for robot in ("talos", "g1"):
        scenario = load_scenario("walk", robot)
        assert isinstance(scenario, WholeBodyWalkScenario)
        assert len(scenario.footsteps) == 22


def test_bad_scenarios_are_refused_by_name(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="unknown robot 'asimo'"):
        load_scenario("walk", "asimo")
    path = tmp_path / "bad.toml"
    path.write_text(SHORT_WALK + "\n[robots.asimo.plan]\nsteps = 3\n")
    with pytest.raises(ScenarioError, match="unknown robots"):
        WholeBodyWalkScenario.from_file(path)
    path.write_text(SHORT_WALK.replace("step_length = 0.3", "step_length = 0.3\nstride = 1"))
    with pytest.raises(ScenarioError, match="stride"):
        WholeBodyWalkScenario.from_file(path)


def test_the_torso_heading_is_the_feet_mean_yaw_the_short_way_round() -> None:
    from footfall.whole_body import mean_yaw

    assert mean_yaw(0.2, 0.6) == pytest.approx(0.4)
    assert abs(mean_yaw(3.0, -3.0)) == pytest.approx(math.pi)  # not 0: across ±π


def test_terrain_and_overrides_are_checked_at_load_time(tmp_path: Path) -> None:
    path = tmp_path / "crater.toml"
    path.write_text(SHORT_WALK.replace('type = "flat"', 'type = "crater"'))
    with pytest.raises(ScenarioError, match="flat or stairs"):
        WholeBodyWalkScenario.from_file(path)
    path.write_text(SHORT_WALK.replace('type = "flat"', 'type = "flat"\nelevation = 0.1'))
    with pytest.raises(ScenarioError, match="starts standing at z = 0"):
        WholeBodyWalkScenario.from_file(path)
    path.write_text(SHORT_WALK + "\n[robots.g1.contrl]\ndcm_gain = 2.0\n")
    with pytest.raises(ScenarioError, match="contrl"):
        WholeBodyWalkScenario.from_file(path, "g1")


def test_stance_slip_is_the_largest_motion_of_a_standing_sole() -> None:
    n = 10
    left = np.zeros((n, 3))
    left[3:6, 0] = [0.0, 0.004, 0.010]  # stands from tick 3 to 5 and slides 1 cm
    left[6:, 0] = 0.5  # swings: not a slip
    yaw = np.zeros(n)
    yaw[5] = np.radians(4.0)
    log = {
        "left_sole": left,
        "right_sole": np.zeros((n, 3)),
        "left_sole_yaw": yaw,
        "right_sole_yaw": np.full(n, np.pi - 0.01),  # stands still across ±π
        "left_stance": np.array([0, 0, 0, 1, 1, 1, 0, 0, 0, 0], dtype=float),
        "right_stance": np.ones(n),
    }
    log["right_sole_yaw"][5:] = -np.pi + 0.01  # wrapped: a 0.02 rad twist
    metrics = stance_slip(log)
    assert metrics["stance_slip_max_m"] == pytest.approx(0.010)
    assert metrics["stance_twist_max_deg"] == pytest.approx(4.0)


def test_a_wbc_table_sets_whole_body_gains_per_robot(tmp_path: Path) -> None:
    path = tmp_path / "gains.toml"
    path.write_text(
        SHORT_WALK
        + "\n[wbc]\nsole_margin = 0\nswing_weight = 2e3\n"
        + "\n[robots.g1.wbc]\nupper_body_posture_weight = 0.5\n"
    )
    talos, g1 = (WholeBodyWalkScenario.from_file(path, robot) for robot in ("talos", "g1"))
    assert talos.settings.wbc_gains.sole_margin == 0.0
    assert talos.settings.wbc_gains.swing_weight == 2e3
    assert talos.settings.wbc_gains.upper_body_posture_weight is None  # the robot's
    assert g1.settings.wbc_gains.upper_body_posture_weight == 0.5
    robot = RobotModel(get_robot("talos"))
    walker = talos.embedding(robot, talos.settings.solver)
    contacts = walker.wbc.controller.contacts
    np.testing.assert_array_equal(contacts["footfall_left_sole"].corners, TALOS.sole.corners())


def test_bad_wbc_keys_are_refused_by_name(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(SHORT_WALK + "\n[wbc]\nswing_wieght = 1.0\n")
    with pytest.raises(ScenarioError, match="swing_wieght"):
        WholeBodyWalkScenario.from_file(path)
    path.write_text(SHORT_WALK + "\n[wbc]\nsole_margin = 0.2\n")
    with pytest.raises(ScenarioError, match="sole margin"):
        WholeBodyWalkScenario.from_file(path)
    path.write_text(SHORT_WALK + '\n[wbc]\nfriction = "high"\n')
    with pytest.raises(ScenarioError, match="friction"):
        WholeBodyWalkScenario.from_file(path)
