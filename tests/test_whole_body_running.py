"""BID running on the whole body: landing swings, sensed touch-downs, a closed loop."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from footfall.centroidal import ComState
from footfall.errors import InvalidInputError, ScenarioError
from footfall.footsteps import FiniteFootGait, Side, straight_walk
from footfall.running import Joystick, RunningController, RunningParameters, RunningPhase
from footfall.scenarios.whole_body_run import TILTED_SOLE, WholeBodyRunScenario, contact_metrics
from footfall.sim import ForceWindow
from footfall.walking import WalkingController, WalkingParameters
from footfall.whole_body import (
    FootMeasurement,
    RunningAdapter,
    SwingTrajectory,
    WalkingAdapter,
    WalkToRunAdapter,
)
from footfall.whole_body.running import CONTACT_WEIGHT_SHARE, LANDING_GAP

START, TARGET = np.array([0.0, -0.1, 0.0]), np.array([0.7, -0.05, 0.0])
WALKING = WalkingParameters(50.0, 0.8)
RUN = Path(__file__).parents[1] / "footfall" / "scenarios" / "data" / "run.toml"


def landing_swing(speed: float) -> SwingTrajectory:
    return SwingTrajectory.plan(START, 0.0, TARGET, 0.0, 0.0, 0.3, 0.08, touchdown_speed=speed)


def test_a_landing_swing_comes_down_at_its_touchdown_speed_and_goes_on() -> None:
    s, h = landing_swing(0.15), 1e-6
    end = s.reference(0.3)
    np.testing.assert_allclose(end.position, TARGET, atol=1e-12)
    np.testing.assert_allclose(end.velocity, [0.0, 0.0, -0.15], atol=1e-9)
    for t in (0.29, 0.31, 0.35):  # the vertical rate is the position's, across the end
        ahead, behind = s.reference(t + h), s.reference(t - h)
        rate = (ahead.position - behind.position) / (2 * h)
        np.testing.assert_allclose(s.reference(t).velocity, rate, atol=1e-6)
    assert s.reference(0.35).position[2] == pytest.approx(-0.15 * 0.05)
    np.testing.assert_allclose(landing_swing(0.0).reference(0.35).position, TARGET, atol=1e-12)


MOVED = TARGET + np.array([0.05, 0.0, 0.0])


def test_a_retimed_swing_continues_the_reference_and_ends_at_the_new_time() -> None:
    s = landing_swing(0.15)
    moved = s.retarget(0.1, MOVED, end_time=0.27)
    before, after = s.reference(0.1), moved.reference(0.1)
    np.testing.assert_allclose(after.position, before.position, atol=1e-12)
    np.testing.assert_allclose(after.velocity, before.velocity, atol=1e-10)
    np.testing.assert_allclose(after.acceleration, before.acceleration, atol=1e-8)
    end = moved.reference(0.27)
    np.testing.assert_allclose(end.position, MOVED, atol=1e-12)
    assert end.velocity[2] == pytest.approx(-0.15)


def adapter() -> RunningAdapter:
    runner = RunningController(
        Joystick([0.0], [2.0]),
        RunningParameters(50.0, stance_time=0.25, touchdown_height=0.95, apex_height=1.03),
        touchdown_from_height=False,
    )
    return RunningAdapter(runner)


APEX = ComState(np.array([0.0, 0.0, 1.03]), np.array([2.0, 0.0, 0.0]))
FALLING = ComState(np.array([0.3, 0.0, 0.94]), np.array([2.0, 0.0, -1.2]))
PUSH = np.array([0.0, 0.0, 2.0 * CONTACT_WEIGHT_SHARE * 50.0 * 9.81])  # [N]


def feet(left: np.ndarray, right: np.ndarray) -> dict[Side, FootMeasurement]:
    soles = {Side.LEFT: [0.55, 0.1, 0.004], Side.RIGHT: [0.1, -0.1, 0.05]}
    forces = {Side.LEFT: left, Side.RIGHT: right}
    return {side: FootMeasurement(np.array(soles[side]), 0.3, forces[side]) for side in Side}


def test_flight_swings_both_feet_and_stance_starts_on_the_landing_foot_only() -> None:
    a = adapter()
    quiet = np.zeros(3)
    flight = a.update(0.0, APEX, None, feet(quiet, quiet))
    assert flight.stance == ()
    landing, other = flight.swing[Side.LEFT], flight.swing[Side.RIGHT]  # stance 0: left
    assert other.touchdown_time > landing.touchdown_time
    assert landing.touchdown_speed > 0.0
    # The swing ends LANDING_GAP above the target, as early as coming down takes.
    target = a.running.target.copy()
    assert landing.target[2] == pytest.approx(target[2] + LANDING_GAP)
    assert landing.touchdown_time == pytest.approx(
        a.running.touchdown_time - LANDING_GAP / landing.touchdown_speed
    )
    np.testing.assert_array_equal(flight.external_force, 0.0)
    # Below the touch-down height without contact it stays in flight; the other foot
    # brushing the ground is no touch-down.
    assert a.update(0.3, FALLING, PUSH, feet(quiet, quiet)).stance == ()
    assert a.update(0.3, FALLING, PUSH, feet(quiet, PUSH)).stance == ()
    stance = a.update(0.31, FALLING, PUSH, feet(PUSH, quiet))
    assert stance.stance == (Side.LEFT,)
    assert a.running.phase is RunningPhase.STANCE
    # The point foot where the sole is measured, on the ground it aimed at.
    np.testing.assert_allclose(a.running.placed[0], [0.55, 0.1, target[2]])
    assert a.touchdown_times == [0.31]
    assert set(stance.swing) == {Side.RIGHT}
    # In stance the force is along the leg, from the foot to the CoM (6.46).
    leg = FALLING.position - a.running.placed[0]
    np.testing.assert_allclose(np.cross(stance.external_force, leg), 0.0, atol=1e-9)


def test_a_runner_without_foot_forces_is_refused() -> None:
    a = adapter()
    with pytest.raises(InvalidInputError, match="foot forces"):
        a.update(0.0, APEX, None)
    with pytest.raises(InvalidInputError, match="touchdown_from_height=False"):
        RunningAdapter(RunningController(Joystick([0.0], [2.0]), RunningParameters(50.0)))


def test_g1_walks_then_runs_with_sensed_touchdowns() -> None:
    scenario = WholeBodyRunScenario.from_file(RUN, "g1")
    assert scenario.walk is not None
    short = replace(scenario, walk=replace(scenario.walk, steps=2))
    run = short.with_duration(2.6).run().runs[0]
    log, metrics = run.log, run.metrics
    start = metrics["run_start_s"]
    assert start == pytest.approx(3 * 0.6, abs=2e-3)  # footstep 3 lands after 3 steps of 0.6 s
    assert not metrics["fell"]
    assert metrics["touchdowns"] >= 2
    assert metrics["flight_time_min_s"] >= 0.04
    assert metrics["qp_failures"] == 0
    assert 0.0 <= metrics["stance_tilted_share"] <= 1.0
    assert metrics["landing_tilt_deg_max"] >= metrics["landing_tilt_deg_median"] >= 0.0
    assert log["qp_contact_force"].shape == log["applied_force"].shape
    t = log["time"]
    for touchdown in log["touchdown_times"]:  # each sensed on its landing foot
        k = int(np.searchsorted(t, touchdown))
        side = "left" if log["stance_side"][k, 0] > 0 else "right"
        assert log[f"{side}_contact_force"][k - 1, 2] > CONTACT_WEIGHT_SHARE * 33.0 * 9.81
        assert log["in_stance"][k - 2, 0] == 0.0


def test_contact_metrics_measure_tilted_stances_and_impulse_gaps() -> None:
    # Flight, a left stance of 10 ticks tilted for its first 4, flight, a right stance.
    ticks = 30
    time = 1e-3 * np.arange(ticks)
    in_stance = np.zeros(ticks)
    in_stance[5:15] = in_stance[20:28] = 1.0
    side = np.where(in_stance > 0, 1.0, 0.0)
    side[20:28] = -1.0
    left_tilt, right_tilt = np.zeros(ticks), np.full(ticks, 2.0 * TILTED_SOLE)
    left_tilt[5:9] = 2.0 * TILTED_SOLE
    right_tilt[20:28] = 0.0
    command = np.zeros((ticks, 3))
    qp = np.zeros((ticks, 3))
    qp[5:15, 1] = 10.0  # 10 N sideways over the first stance: 0.1 N s off the command
    ground = qp.copy()
    ground[20:28, 0] = -50.0  # 0.4 N s the QP did not ask for
    angular = np.zeros((ticks, 6))
    angular[:, 5] = 2.0
    log = {
        "time": time,
        "in_stance": in_stance[:, None],
        "stance_side": side[:, None],
        "left_sole_tilt": left_tilt,
        "right_sole_tilt": right_tilt,
        "touchdown_times": np.array([time[5], time[20]]),
        "force_command": command,
        "qp_contact_force": qp,
        "applied_force": ground,
        "base_velocity": angular,
    }
    metrics = contact_metrics(log, np.ones(ticks, dtype=bool))
    assert metrics["landing_tilt_deg_max"] == pytest.approx(np.degrees(2.0 * TILTED_SOLE))
    assert metrics["landing_tilt_deg_median"] == pytest.approx(np.degrees(TILTED_SOLE))
    assert metrics["stance_tilted_share"] == pytest.approx(4 / 18)
    assert metrics["qp_impulse_gap_median_ns"] == pytest.approx(0.05)  # 0.1 and 0
    assert metrics["ground_impulse_gap_median_ns"] == pytest.approx(0.2)  # 0 and 0.4
    assert metrics["base_angular_speed_rms_radps"] == pytest.approx(2.0)


def test_a_scenario_that_ends_before_the_handover_reports_no_run(tmp_path: Path) -> None:
    scenario = WholeBodyRunScenario.from_file(RUN, "g1").with_duration(0.2)
    result = scenario.run()
    assert result.runs[0].metrics["run_start_s"] is None
    assert "touchdowns" not in result.runs[0].metrics
    assert scenario.figures(result, tmp_path) == []  # no joystick path, no footholds


def test_a_handover_outside_the_walk_is_refused() -> None:
    footsteps = straight_walk(3, 0.2, 0.2, 0.6)
    walking = WalkingAdapter(WalkingController(footsteps, FiniteFootGait(), WALKING))
    for handover in (1, len(footsteps) - 1):
        with pytest.raises(InvalidInputError, match="hand-over footstep"):
            WalkToRunAdapter(walking, handover, lambda *_: adapter())


def test_without_a_walk_the_run_begins_at_once_from_standing(tmp_path: Path) -> None:
    path = tmp_path / "hop.toml"
    path.write_text(
        'kind = "whole-body-run"\nname = "hop"\ndescription = "hop in place"\nduration = 0.45\n'
        "[run]\ntimes = [1.0]\nspeeds = [0.0]\n"
        "[gait]\nflight_fraction = 0.35\ntouchdown_leg = 0.97\ntouchdown_height = 0.96\n"
        "apex_rise = 0.02\n"
    )
    run = WholeBodyRunScenario.from_file(path, "g1").run().runs[0]
    assert run.metrics["run_start_s"] == 0.0
    assert run.log["in_stance"][0, 0] == 1.0  # stance 0 on the left foot at t = 0
    assert run.log["stance_side"][0, 0] == 1.0
    assert not run.metrics["fell"]
    assert run.metrics["touchdowns"] >= 1  # after the first flight


def test_the_walk_closes_in_to_the_runs_footholds_over_its_narrowing_steps() -> None:
    scenario = WholeBodyRunScenario.from_file(RUN, "g1")
    assert scenario.walk is not None
    walk = replace(scenario.walk, narrowing_steps=4)
    left, right = np.array([0.0, 0.12, 0.0]), np.array([0.0, -0.12, 0.0])
    offset = scenario.lateral_offset
    footsteps = walk.footsteps(left, right, offset)
    plain = replace(walk, narrowing_steps=0).footsteps(left, right, offset)
    assert len(footsteps) == len(plain) == walk.steps + 5  # standing two, steps + 2, closing
    half_widths = [abs(f.position[1]) for f in footsteps]
    assert half_widths[:2] == pytest.approx([0.12, 0.12])  # the feet stand where they stand
    assert half_widths[2:5] == pytest.approx([0.12 - k / 4 * (0.12 - offset) for k in (1, 2, 3)])
    assert half_widths[5:] == pytest.approx([offset] * (len(footsteps) - 5))
    for narrowed, straight in zip(footsteps, plain, strict=True):  # only y moves
        assert narrowed.side is straight.side
        assert narrowed.position[[0, 2]] == pytest.approx(straight.position[[0, 2]])
        assert narrowed.touchdown_time == straight.touchdown_time
    assert [abs(f.position[1]) for f in plain] == pytest.approx([0.12] * len(plain))


def test_a_negative_narrowing_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "run.toml"
    text = RUN.read_text()
    assert "narrowing_steps = 4" in text
    path.write_text(text.replace("narrowing_steps = 4", "narrowing_steps = -1"))
    with pytest.raises(ScenarioError, match="narrowing_steps"):
        WholeBodyRunScenario.from_file(path, "g1")


@pytest.mark.parametrize(("robot", "speed"), [("g1", 3.0), ("talos", 2.0)])
def test_run_turn_curves_through_90_degrees_on_5_m_then_turns_45_within_a_second(
    robot: str, speed: float
) -> None:
    scenario = WholeBodyRunScenario.from_file("run-turn", robot)
    start = ComState(np.zeros(3), np.array([speed, 0.0, 0.0]))
    path = scenario.joystick(0.0, start, 0.0, Side.LEFT)
    knots = np.array(scenario.times)
    turning = np.nonzero(np.array(scenario.yaw_rates) > 0.0)[0]
    assert turning.tolist() == [2, 3, 6, 7]  # two turns, each held between two knots
    # The curve, held at v / 5 m from knot 2 to knot 3: a chord of 2 R sin(Δθ / 2).
    (x0, y0, heading0), (x1, y1, heading1) = path.pose(knots[2]), path.pose(knots[3])
    held = heading1 - heading0
    assert held == pytest.approx(speed / 5.0 * (knots[3] - knots[2]), rel=1e-9)
    assert np.hypot(x1 - x0, y1 - y0) == pytest.approx(2 * 5.0 * np.sin(held / 2), rel=1e-3)
    # With its ramps in and out, the curve turns by 90°, the second turn by 45° in 1 s.
    assert path.pose(knots[5])[2] - path.pose(knots[1])[2] == pytest.approx(np.pi / 2, abs=1e-4)
    assert path.pose(knots[8])[2] - path.pose(knots[5])[2] == pytest.approx(np.pi / 4, abs=1e-4)
    assert knots[8] - knots[5] == pytest.approx(1.0)
    assert set(scenario.speeds[:-1]) == {speed}  # at the run speed throughout both turns


@pytest.mark.parametrize(("robot", "mass"), [("g1", 33.34), ("talos", 90.27)])
def test_run_forces_are_fig_6_15s_scaled_by_mass_and_act_at_its_times_of_the_run(
    robot: str, mass: float
) -> None:
    scenario = WholeBodyRunScenario.from_file("run-forces", robot)
    backwards, sideways = scenario.perturbations
    assert isinstance(backwards, ForceWindow)
    assert isinstance(sideways, ForceWindow)
    assert scenario.walk is not None  # the run begins as its last footstep lands
    run_start = (scenario.walk.steps + 1) * scenario.walk.step_duration  # 4.2 s
    assert (backwards.start - run_start, backwards.end - run_start) == pytest.approx((3.5, 4.5))
    assert (sideways.start - run_start, sideways.end - run_start) == pytest.approx((5.5, 6.5))
    np.testing.assert_allclose(backwards.force, [-150.0 * mass / 76.0, 0.0, 0.0], atol=0.1)
    np.testing.assert_allclose(sideways.force, [0.0, 80.0 * mass / 76.0, 0.0], atol=0.1)
