"""Whole-body balance in MuJoCo: standing, CoM tracking and lifting a foot (Talos, G1).

The controller reads the simulator's ground-truth state through the bridge each 1 ms tick,
updates the Pinocchio model, asks the whole-body QP for torques and applies them. The CoM
follows its reference by a PD law on the CoM force, F_ext,des = m (c̈_ref + k_p e + k_d ė)
+ m g with poles from Sec. 3.2; the torso keeps its initial orientation.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import SimulationDivergedError
from footfall.robot import RobotDescription, RobotModel
from footfall.sim.mujoco_sim import MujocoRobot
from footfall.sim.perturbations import Perturbation, perturbation_force, pushes_between
from footfall.wbc import SolveStatus, WbcGains
from footfall.whole_body import BalanceController, BalanceScript, WholeBodyEmbedding, com_sine


@dataclass(frozen=True)
class BalanceResult:
    """Metrics and the CoM log of a balance run."""

    metrics: dict[str, float | int | bool]
    time: FloatArray
    com: FloatArray
    com_reference: FloatArray
    sole_heights: FloatArray  # (k, 2): left and right sole heights [m]
    joint_positions: FloatArray  # (k, n_act) [rad], the model's joint order


def run_balance(
    description: RobotDescription,
    duration: float,
    script: BalanceScript | None = None,
    com_poles: tuple[float, float] = (-8.0, -8.0),
    setup: Callable[[RobotModel], BalanceScript] | None = None,
    perturbations: Sequence[Perturbation] = (),
    posture: Mapping[str, float] | None = None,
    gains: WbcGains | None = None,
) -> BalanceResult:
    """Simulate balance under ``script`` (default: stand still) for ``duration`` [s].

    ``perturbations`` act on the root body (pelvis/base), unknown to the controller: forces
    at its CoM, and pushes as impulses m Δv (m the robot's mass), which change the CoM
    velocity by Δv. ``posture`` replaces joint
    angles [rad] of the posture task's reference (say, beyond a limit, which the QP's joint
    limit bounds must then hold).

    Raises
    ------
    RobotModelError
        ``posture`` names a joint the robot lacks.
    """
    robot = RobotModel(description)
    sim = MujocoRobot(description, robot)
    robot.update(*sim.state())
    if setup is not None:
        script = setup(robot)
    start = robot.com.copy()
    script = script or com_sine(0.0, 1.0, start)
    m = robot.total_mass
    embedding = WholeBodyEmbedding(robot, BalanceController(m, script, com_poles), gains)
    for joint, angle in (posture or {}).items():
        embedding.wbc.posture.reference[robot.joint_index(joint)] = angle
    times, coms, refs, ticks, soles, joints = [], [], [], [], [], []
    failures, torque_ratio, fell = 0, 0.0, False
    for _ in range(round(duration / sim.dt)):
        t = sim.time
        begin = time.perf_counter()
        velocity_change = pushes_between(perturbations, t, t + sim.dt)
        if velocity_change.any():
            sim.impulse(sim.root_body, m * velocity_change)
        sim.push(sim.root_body, perturbation_force(perturbations, t))
        robot.update(*sim.state())
        tick = embedding.update(t)
        result, c_ref = tick.result, tick.command.centroidal.diagnostics["com_ref"]
        ticks.append(time.perf_counter() - begin)
        failures += int(result.status is not SolveStatus.OPTIMAL)
        torque_ratio = max(
            torque_ratio, float(np.max(np.abs(result.torques) / robot.torque_limits))
        )
        try:
            sim.step(result.torques)
        except SimulationDivergedError:
            fell = True  # flung away: the simulation blew up; the log ends here
            break
        times.append(t)
        coms.append(robot.com.copy())
        refs.append(np.array(c_ref))
        soles.append(
            [robot.frame_placement(f"footfall_{s}_sole").translation[2] for s in ("left", "right")]
        )
        joints.append(robot.q[7:])
        if robot.com[2] < 0.6 * start[2]:
            fell = True
            break
    com, ref = np.array(coms).reshape(-1, 3), np.array(refs).reshape(-1, 3)
    error = np.linalg.norm((com - ref)[:, :2], axis=1) if times else np.zeros(1)
    metrics: dict[str, float | int | bool] = {
        "fell": fell,
        "duration_s": float(times[-1]) if times else 0.0,
        "com_error_rms_m": float(np.sqrt(np.mean(error**2))),
        "com_error_max_m": float(error.max()),
        "max_torque_ratio": torque_ratio,
        "qp_failures": failures,
        "tick_ms_median": 1e3 * float(np.median(ticks)),
        "tick_ms_p99": 1e3 * float(np.percentile(ticks, 99)),
    }
    return BalanceResult(metrics, np.array(times), com, ref, np.array(soles), np.array(joints))
