"""Joint limits held by the QP's constraint-attractor bounds (Sec. 3.3) in closed loop."""

import pytest

from footfall.robot import G1, TALOS, RobotDescription, RobotModel
from footfall.scenarios.stand import balance_metrics, simulate_standing


@pytest.mark.parametrize(
    ("description", "joint", "beyond"),
    [(TALOS, "arm_left_4_joint", 0.8), (G1, "left_elbow_joint", 0.8)],
    ids=["talos", "g1"],
)
def test_a_posture_beyond_the_limit_stops_at_the_limit(
    description: RobotDescription, joint: str, beyond: float
) -> None:
    robot = RobotModel(description)
    index = robot.joint_index(joint)
    upper = float(robot.model.upperPositionLimit[7 + index])
    run = simulate_standing(description, 2.0, posture={joint: upper + beyond})
    assert balance_metrics(run)["fell"] is False
    trajectory = run.log["joint_positions"][:, index]
    # The joint reaches the limit (the attractor lets it approach asymptotically) ...
    assert trajectory.max() > upper - 0.02
    # ... and stays below it, but for the discretisation of a 1 ms step (3.3: the
    # attractor's bound holds in continuous time; 1 mrad covers the explicit step here).
    assert trajectory.max() <= upper + 1e-3
