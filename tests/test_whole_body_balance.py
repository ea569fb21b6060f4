"""The standing-balance adapter: the CoM PD force law and its scripts, robot-free."""

import numpy as np
import pytest

from footfall.centroidal import ComState
from footfall.footsteps import Side
from footfall.math import TrajectoryPoint
from footfall.whole_body import BalanceController, BalanceReference, com_sine

MASS = 50.0  # [kg]


def test_at_its_reference_the_law_asks_for_the_weight_and_pulls_back_otherwise() -> None:
    at = np.array([0.0, 0.0, 0.8])
    still = BalanceReference(TrajectoryPoint(at, np.zeros(3), np.zeros(3)))
    balance = BalanceController(MASS, lambda t: still, com_poles=(-8.0, -8.0))
    command = balance.update(0.0, ComState(at, np.zeros(3)), None)
    np.testing.assert_allclose(command.external_force, [0.0, 0.0, MASS * 9.81])
    assert command.stance == (Side.LEFT, Side.RIGHT)
    assert command.swing == {}
    assert command.heading is None
    np.testing.assert_array_equal(command.centroidal.diagnostics["com_ref"], at)
    # (s + 8)² = s² + 16 s + 64: 1 cm off and 0.1 m/s away, pulled back by m (64 e + 16 ė).
    moved = balance.update(
        0.0, ComState(at + np.array([0.01, 0.0, 0.0]), np.array([0.1, 0.0, 0.0])), None
    )
    assert moved.external_force[0] == pytest.approx(-MASS * (64 * 0.01 + 16 * 0.1))


def test_com_sine_sways_sideways_with_consistent_derivatives() -> None:
    start = np.array([0.0, 0.0, 0.8])
    script = com_sine(0.04, 0.5, start)
    h = 1e-6
    for t in (0.1, 0.7, 1.3):
        now, ahead, behind = script(t).com, script(t + h).com, script(t - h).com
        np.testing.assert_allclose(
            now.velocity, (ahead.position - behind.position) / (2 * h), atol=1e-7
        )
        np.testing.assert_allclose(
            now.acceleration, (ahead.velocity - behind.velocity) / (2 * h), atol=1e-5
        )
        assert now.position[0] == now.position[2] - 0.8 == 0.0
        assert abs(now.position[1]) <= 0.04
