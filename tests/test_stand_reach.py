"""A hand reaching targets while standing: a task the scenario adds, no controller change."""

from pathlib import Path

import numpy as np
import pytest

from footfall.errors import ScenarioError
from footfall.scenarios.stand_reach import StandReachScenario

DATA = Path(__file__).resolve().parents[1] / "footfall/scenarios/data/stand-reach.toml"


def short_reach(tmp_path: Path) -> Path:
    """Two of the built-in targets, half as long each (the CI share of `stand-reach`)."""
    text = DATA.read_text().replace("move_time = 1.0", "move_time = 0.6")
    text = text.replace("hold_time = 1.0", "hold_time = 0.4")
    path = tmp_path / "reach.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("robot", ["talos", "g1"])
def test_the_hand_reaches_each_target_within_1_cm_and_the_robot_stands(
    robot: str, tmp_path: Path
) -> None:
    scenario = StandReachScenario.from_file(short_reach(tmp_path), robot)
    scenario = scenario.with_duration(1.0 + 2 * scenario.reach.period + 0.05)
    result = scenario.run()
    metrics = result.metrics
    assert metrics["fell"] is False
    assert metrics["qp_failures"] == 0
    assert len(metrics["reach_errors_m"]) == 2
    assert metrics["reach_error_max_m"] < 0.01  # the bound [m]
    hand = result.log[f"{scenario.reach.frame}_position"]
    start = hand[0]
    # It did move: 10+ cm forward and up to the first target, measured on the true hand.
    assert np.linalg.norm(hand - start, axis=1).max() > 0.1
    assert metrics["com_error_max_m"] < 0.005  # the CoM held while the arm moves [m]


def test_a_frame_the_robot_lacks_is_refused_by_name(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(DATA.read_text().replace('"gripper_left_base_link"', '"left_hand"'))
    with pytest.raises(ScenarioError, match="'left_hand' is not a frame of talos"):
        StandReachScenario.from_file(path, "talos")
    path.write_text(DATA.read_text().replace("[0.00, 0.00, 0.00],\n]", "[0.0, 0.0],\n]", 1))
    with pytest.raises(ScenarioError, match=r"reach.targets\[3\]"):
        StandReachScenario.from_file(path, "talos")
