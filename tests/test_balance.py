import numpy as np
import pytest

from footfall.robot import G1, TALOS
from footfall.scenarios.balance import run_balance
from footfall.whole_body import com_sine, foot_lifts

ROBOTS = {"talos": TALOS, "g1": G1}


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_stands_10_s(name: str) -> None:
    result = run_balance(ROBOTS[name], 10.0)
    assert result.metrics["fell"] is False
    assert result.metrics["qp_failures"] == 0
    assert result.metrics["max_torque_ratio"] <= 1.0 + 1e-6
    assert result.metrics["com_error_max_m"] < 0.005  # [m]


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_tracks_a_lateral_com_sine(name: str) -> None:
    result = run_balance(
        ROBOTS[name], 6.0, setup=lambda robot: com_sine(0.04, 0.5, robot.com.copy())
    )
    assert result.metrics["fell"] is False
    assert result.metrics["com_error_rms_m"] < 0.01  # the bound [m]
    assert np.ptp(result.com[:, 1]) > 0.07  # it did sway ±4 cm


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_lifts_each_foot_10_cm_for_2_s(name: str) -> None:
    result = run_balance(ROBOTS[name], 14.0, setup=lambda robot: foot_lifts(robot)[0])
    assert result.metrics["fell"] is False
    assert result.metrics["qp_failures"] == 0
    heights = result.sole_heights
    for side, window in ((0, (2.6, 4.4)), (1, (9.6, 11.4))):  # the holds, left then right
        held = heights[(result.time > window[0]) & (result.time < window[1]), side]
        assert held.min() > 0.09  # [m]: lifted by 10 cm and held
        assert held.max() < 0.11
    assert np.abs(heights[-1]).max() < 0.005  # both feet back on the ground
