import numpy as np
import pytest

from footfall.robot import G1, TALOS
from footfall.scenarios.stand import balance_metrics, simulate_standing
from footfall.whole_body import com_sine, foot_lifts

ROBOTS = {"talos": TALOS, "g1": G1}


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_stands_10_s(name: str) -> None:
    metrics = balance_metrics(simulate_standing(ROBOTS[name], 10.0))
    assert metrics["fell"] is False
    assert metrics["qp_failures"] == 0
    assert metrics["max_torque_ratio"] <= 1.0 + 1e-6
    assert metrics["com_error_max_m"] < 0.005  # [m]


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_tracks_a_lateral_com_sine(name: str) -> None:
    run = simulate_standing(
        ROBOTS[name], 6.0, script=lambda robot: com_sine(0.04, 0.5, robot.com.copy())
    )
    metrics = balance_metrics(run)
    assert metrics["fell"] is False
    assert metrics["com_error_rms_m"] < 0.01  # the bound [m]
    assert np.ptp(run.log["com"][:, 1]) > 0.07  # it did sway ±4 cm


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_lifts_each_foot_10_cm_for_2_s(name: str) -> None:
    run = simulate_standing(ROBOTS[name], 14.0, script=lambda robot: foot_lifts(robot)[0])
    metrics = balance_metrics(run)
    assert metrics["fell"] is False
    assert metrics["qp_failures"] == 0
    time = run.log["time"]
    heights = np.column_stack((run.log["left_sole"][:, 2], run.log["right_sole"][:, 2]))
    for side, window in ((0, (2.6, 4.4)), (1, (9.6, 11.4))):  # the holds, left then right
        held = heights[(time > window[0]) & (time < window[1]), side]
        assert held.min() > 0.09  # [m]: lifted by 10 cm and held
        assert held.max() < 0.11
    assert np.abs(heights[-1]).max() < 0.005  # both feet back on the ground
