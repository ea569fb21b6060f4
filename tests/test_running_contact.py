"""The BID runner driven by sensed contact: touch-downs when the robot's foot lands."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from footfall.centroidal import ComState
from footfall.errors import InvalidGainError, InvalidInputError
from footfall.running import (
    Joystick,
    RunningController,
    RunningParameters,
    RunningPhase,
    apex_height,
    ballistic_state,
    time_to_touchdown,
)

PARAMETERS = RunningParameters(50.0, stance_time=0.25, touchdown_height=0.95, apex_height=1.03)
APEX = ComState(np.array([0.0, 0.0, 1.03]), np.array([2.0, 0.0, 0.0]))


def runner(from_height: bool) -> RunningController:
    return RunningController(Joystick([0.0], [2.0]), PARAMETERS, touchdown_from_height=from_height)


def test_touchdown_time_is_the_ballistic_one() -> None:
    controller = runner(False)
    assert math.isnan(controller.touchdown_time)
    controller.update(0.0, APEX)
    expected = time_to_touchdown(1.03, 0.0, controller.touchdown_height)  # (6.6)
    assert controller.touchdown_time == pytest.approx(expected, abs=1e-12)


def test_sensed_contact_waits_for_the_foot() -> None:
    sensed, by_height = runner(False), runner(True)
    for controller in (sensed, by_height):
        controller.update(0.0, APEX)
    late = controller.touchdown_time + 0.01  # the CoM has passed z_TD, no foot down yet
    state = ballistic_state(APEX.position, APEX.velocity, late)
    com = ComState(state.position, state.velocity)
    assert by_height.update(late, com).support == (0,)
    assert sensed.update(late, com).support == ()
    foot = sensed.target + np.array([0.02, -0.01, 0.0])  # it landed beside its target
    sensed.touch_down(late, com, foot)
    command = sensed.update(late, com)
    assert sensed.phase is RunningPhase.STANCE
    assert command.support == (0,)
    np.testing.assert_array_equal(sensed.placed[0], foot)
    assert sensed.stance_end_time == pytest.approx(late + PARAMETERS.stance_time)
    assert sensed.touchdown_time > sensed.stance_end_time  # the next one, after a flight
    with pytest.raises(InvalidInputError, match="stance 0 goes on"):
        sensed.touch_down(late, com)


def test_a_touchdown_above_the_apex_takes_off_to_just_above_itself() -> None:
    """A robot may land early from a high flight: the stance is planned, not refused."""
    controller = runner(False)
    controller.update(0.0, APEX)
    high = ComState(np.array([0.3, 0.0, 1.10]), np.array([2.0, 0.0, -0.5]))  # apex 1.03
    controller.touch_down(0.1, high)

    def rhs(t: float, s: np.ndarray) -> np.ndarray:
        force = controller.update(t, ComState(s[:3], s[3:])).external_force
        return np.concatenate((s[3:], force / PARAMETERS.mass + [0.0, 0.0, -9.81]))

    end = controller.stance_end_time - 1e-9
    state = np.concatenate((high.position, high.velocity))
    stance = solve_ivp(rhs, (0.1, end), state, rtol=1e-11, atol=1e-11)
    z, vz = stance.y[2, -1], stance.y[5, -1]
    expected = 1.10 + PARAMETERS.min_apex_clearance  # above the touch-down, by the guard's
    assert apex_height(z, vz) == pytest.approx(expected, abs=1e-6)


def stance_apex(impact_replan: float | None, impact: float) -> float:
    """Return the apex [m] after a stance whose first 20 ms carry ``impact`` [N] upwards.

    The runner is sampled as on a robot, its force held over each 0.1 ms tick (a
    variable-step integrator would re-plan from a trial state).
    """
    parameters = replace(PARAMETERS, impact_replan=impact_replan)
    controller = RunningController(Joystick([0.0], [2.0]), parameters, touchdown_from_height=False)
    controller.update(0.0, APEX)
    x, v = np.array([0.3, 0.0, 0.95]), np.array([2.0, 0.0, -0.9])
    controller.touch_down(0.1, ComState(x, v))
    t, dt = 0.1, 1e-4
    for _ in range(round(parameters.stance_time / dt)):
        force = controller.update(t, ComState(x, v)).external_force.copy()
        if t < 0.12:
            force[2] += impact
        a = force / parameters.mass + np.array([0.0, 0.0, -9.81])
        x, v, t = x + v * dt + 0.5 * a * dt**2, v + a * dt, t + dt
    return apex_height(x[2], v[2])


def test_an_impact_replan_reaches_the_planned_apex_despite_a_landing_impact() -> None:
    planned = stance_apex(None, 0.0)
    assert stance_apex(0.03, 0.0) == pytest.approx(planned, abs=1e-5)  # on plan: the same apex
    assert abs(stance_apex(None, 400.0) - planned) > 0.03  # the frozen plan rides high
    assert stance_apex(0.03, 400.0) == pytest.approx(planned, abs=1e-4)
    with pytest.raises(InvalidGainError, match="inside the stance"):
        replace(PARAMETERS, impact_replan=PARAMETERS.stance_time)
