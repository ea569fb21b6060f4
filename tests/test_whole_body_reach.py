"""A hand position task on Talos standing in MuJoCo: a new task, no change to the controller."""

import numpy as np

from footfall.math import TrajectoryPoint
from footfall.robot import TALOS, RobotModel
from footfall.sim.mujoco_sim import MujocoRobot
from footfall.wbc import FrameAxes, FrameReference, FrameTask, SolveStatus
from footfall.whole_body import BalanceController, BalanceReference, WholeBodyEmbedding

HAND = "gripper_left_base_link"


def test_the_left_hand_reaches_a_target_while_talos_keeps_its_balance() -> None:
    robot = RobotModel(TALOS)
    sim = MujocoRobot(TALOS, robot)
    robot.update(*sim.state())
    target = robot.frame_placement(HAND).translation + np.array([0.15, 0.0, 0.10])  # [m]
    com = robot.com.copy()
    still = BalanceReference(
        TrajectoryPoint(com, np.zeros(3), np.zeros(3)), frame_targets={HAND: FrameReference(target)}
    )
    hand = FrameTask(HAND, 1e3, (-10.0, -10.0), FrameAxes.POSITION, "left_hand")
    balance = BalanceController(robot.total_mass, lambda t: still)
    embedding = WholeBodyEmbedding(robot, balance, extra_tasks=[hand])
    distance = []
    for _ in range(1000):  # 1 s
        robot.update(*sim.state())
        tick = embedding.update(sim.time)
        assert tick.result.status is SolveStatus.OPTIMAL
        sim.step(tick.result.torques)
        distance.append(float(np.linalg.norm(robot.frame_placement(HAND).translation - target)))
    assert distance[0] > 0.17  # [m]: 18 cm away at the start
    assert np.all(np.diff(distance[::100]) < 0.0)  # closer every 100 ms
    assert distance[-1] < 0.01  # within 1 cm after 1 s
    assert np.linalg.norm(robot.com[:2] - com[:2]) < 0.01  # the CoM stayed over the feet
