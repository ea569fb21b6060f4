"""Whole-body balance in MuJoCo: standing, CoM tracking and lifting a foot (Talos, G1).

The controller reads the simulator's ground-truth state through the bridge each 1 ms tick,
updates the Pinocchio model, asks the whole-body QP for torques and applies them. The CoM
follows its reference by a PD law on the CoM force, F_ext,des = m (c̈_ref + k_p e + k_d ė)
+ m g with poles from Sec. 3.2; the torso keeps its initial orientation.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import SimulationDivergedError
from footfall.math import (
    QuaternionPoint,
    TrajectoryPoint,
    from_rotation_matrix,
    pole_placement_gains,
    quintic_blend,
)
from footfall.robot import RobotDescription, RobotModel
from footfall.sim.mujoco_sim import MujocoRobot
from footfall.sim.perturbations import Perturbation, perturbation_force, pushes_between
from footfall.wbc import FootTarget, WbcGains, WbcReferences, WholeBodyController


@dataclass(frozen=True)
class BalanceCommand:
    """References of one tick: CoM (position, velocity, acceleration) and contacts."""

    com: tuple[FloatArray, FloatArray, FloatArray]
    stance: tuple[str, ...]
    swing: dict[str, FootTarget]


Script = Callable[[float, RobotModel], BalanceCommand]
"""(t [s], robot) → the references for that instant."""


def com_sine(amplitude: float, frequency: float, start: FloatArray) -> Script:
    """Return a script: both feet down, the CoM swaying sideways ±``amplitude`` [m]."""
    omega = 2.0 * math.pi * frequency

    def script(t: float, robot: RobotModel) -> BalanceCommand:
        y = amplitude * np.array([0.0, math.sin(omega * t), 0.0])
        v = amplitude * omega * np.array([0.0, math.cos(omega * t), 0.0])
        a = -(omega**2) * y
        return BalanceCommand((start + y, v, a), ("left", "right"), {})

    return script


def _triple(point: TrajectoryPoint) -> tuple[FloatArray, FloatArray, FloatArray]:
    return point.position, point.velocity, point.acceleration


def foot_lifts(robot: RobotModel, height: float = 0.10, hold: float = 2.0) -> tuple[Script, float]:
    """Return a script that lifts each foot in turn, and its duration [s].

    Per side: shift the CoM over the other foot (1.5 s), lift ``height`` [m] (1 s), hold
    ``hold`` [s], put down (1 s), shift back to the middle (1.5 s).
    """
    soles = {s: robot.frame_placement(f"footfall_{s}_sole") for s in ("left", "right")}
    centre = robot.com.copy()
    shift, move = 1.5, 1.0
    cycle = 2 * shift + 2 * move + hold

    def script(t: float, robot: RobotModel) -> BalanceCommand:
        index = min(int(t // cycle), 1)
        lifted = ("left", "right")[index]
        standing = "right" if lifted == "left" else "left"
        tau = t - index * cycle
        over = centre.copy()
        over[:2] = soles[standing].translation[:2]
        over[:2] = centre[:2] + 0.9 * (over[:2] - centre[:2])  # just inside the stance sole
        if tau < shift:
            com = quintic_blend(tau, shift, centre, over)
        elif tau < shift + 2 * move + hold:
            com = quintic_blend(0.0, 1.0, over, over)
        else:
            com = quintic_blend(tau - shift - 2 * move - hold, shift, over, centre)
        if shift <= tau < shift + 2 * move + hold:
            rest = soles[lifted].translation
            up = rest + np.array([0.0, 0.0, height])
            if tau < shift + move:
                foot = quintic_blend(tau - shift, move, rest, up)
            elif tau < shift + move + hold:
                foot = quintic_blend(0.0, 1.0, up, up)
            else:
                foot = quintic_blend(tau - shift - move - hold, move, up, rest)
            orientation = QuaternionPoint(
                from_rotation_matrix(soles[lifted].rotation), np.zeros(4), np.zeros(4)
            )
            target = FootTarget(foot.position, foot.velocity, foot.acceleration, orientation)
            return BalanceCommand(_triple(com), (standing,), {lifted: target})
        return BalanceCommand(_triple(com), ("left", "right"), {})

    return script, 2 * cycle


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
    script: Script | None = None,
    com_poles: tuple[float, float] = (-8.0, -8.0),
    setup: Callable[[RobotModel], Script] | None = None,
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
    controller = WholeBodyController(robot, gains)
    for joint, angle in (posture or {}).items():
        controller.posture[robot.joint_index(joint)] = angle
    robot.update(*sim.state())
    if setup is not None:
        script = setup(robot)
    start = robot.com.copy()
    script = script or com_sine(0.0, 1.0, start)
    torso = QuaternionPoint(
        from_rotation_matrix(robot.frame_placement(description.torso_frame).rotation),
        np.zeros(4),
        np.zeros(4),
    )
    k_p, k_d = pole_placement_gains(com_poles)  # negative: ë = k_p e + k_d ė
    m = robot.total_mass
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
        command = script(t, robot)
        c_ref, v_ref, a_ref = command.com
        acceleration = a_ref + k_p * (robot.com - c_ref) + k_d * (robot.com_velocity - v_ref)
        force = m * acceleration + np.array([0.0, 0.0, m * 9.81])
        result = controller.solve(WbcReferences(force, command.stance, command.swing, torso))
        ticks.append(time.perf_counter() - begin)
        failures += int(result.status != "optimal")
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
