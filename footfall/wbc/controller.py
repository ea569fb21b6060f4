"""The whole-body controller: tasks of Sec. 4.2 in the weighted QP of Sec. 4.3.

Per tick (after ``RobotModel.update``): contact maps (4.1)–(4.4) for the soles in stance,
the input dynamics (4.5)–(4.7), the tasks — CoM wrench with angular momentum regulation
(4.9)–(4.13), foot accelerations (4.14)–(4.21) (zero in stance at a high weight, tracking
in swing at a weight 10 times lower; footnote 4 has about 100), torso orientation by
quaternion tracking (4.22)–(4.25), posture (4.26)–(4.27) — the regularization (4.28) on
the diagonal of H, and the QP (4.31) with torque limits, 0 ≤ ρ ≤ ρ_max and joint limits
by constraint attractors (Sec. 3.3). Contact corners sit ``sole_margin`` inside the
soles' edges.

If the QP fails, no NaN or unbounded torque leaves the controller: the last valid torques,
clipped to the limits, are sent again (zero torques before any valid solution), and the
result says so.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from footfall._typing import FloatArray
from footfall.math import (
    AttractorPoles,
    MotionLimits,
    QuaternionGains,
    QuaternionPoint,
    acceleration_bounds,
    angular_acceleration_command,
    from_rotation_matrix,
    pole_placement_gains,
)
from footfall.robot.model import RobotModel, sole_frame_name
from footfall.wbc.contacts import ContactMaps, SoleContact, contact_maps
from footfall.wbc.dynamics import InputDynamics, input_dynamics
from footfall.wbc.qp import QpProblem, QpSolver, assemble
from footfall.wbc.tasks import (
    Task,
    acceleration_task,
    com_wrench_task,
    joint_acceleration_task,
)


@dataclass(frozen=True)
class WbcGains:
    """Weights, gains and limits of the whole-body controller.

    Weights are per task row; the thesis balances them by hand, these work for Talos and G1.
    """

    com_force_weight: float = 1.0  # [1/N²]
    com_torque_weight: float = 0.1  # [1/(N m)²]
    angular_momentum_gain: float = 5.0  # k_h,l [1/s] of (4.10)
    stance_weight: float = 1e5  # per unit input change (see tasks.acceleration_task)
    # Footnote 4 lowers the swing weight about 100 times; 10 times here: at 100 the swing
    # foot lagged its reference by up to 9 cm on stairs (torque-limited legs).
    swing_weight: float = 1e4
    foot_poles: tuple[float, float] = (-25.0, -25.0)  # [1/s]
    torso_weight: float = 10.0
    torso_poles: tuple[float, float] = (-10.0, -10.0)
    posture_weight: float = 1e-2  # legs, per (rad/s²)² of joint acceleration error
    # Arms, waist and head; None: the robot's (RobotDescription.upper_body_posture_weight).
    upper_body_posture_weight: float | None = None
    posture_poles: tuple[float, float] = (-6.0, -6.0)
    # Regularization keeps H well conditioned (cond < 1e12) for the active-set solver.
    torque_regularization: float = 1e-4
    force_regularization: float = 1e-5
    friction: float = 0.7
    # Contact corners this far inside the sole's edges [m]; None: the robot's
    # (RobotDescription.sole_margin).
    sole_margin: float | None = None
    max_contact_force: float = 3000.0  # ρ_max [N]
    joint_limit_poles: AttractorPoles = field(
        default_factory=lambda: AttractorPoles((-30.0, -30.0), -50.0)
    )


@dataclass(frozen=True)
class FootTarget:
    """A swing foot's reference: position, velocity, acceleration [m, m/s, m/s²] and orientation."""

    position: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    orientation: QuaternionPoint


@dataclass(frozen=True)
class WbcReferences:
    """What the tasks should do this tick.

    Attributes
    ----------
    external_force
        F_ext,des [N] on the CoM (walking (5.63), running (6.45), or a balance law).
    stance
        Feet in contact, from ("left", "right").
    swing
        References of the other feet.
    torso
        Orientation reference of the torso (world), unit quaternion [η, ε] with rates.
    """

    external_force: FloatArray
    stance: tuple[str, ...]
    swing: dict[str, FootTarget]
    torso: QuaternionPoint


@dataclass(frozen=True)
class WbcResult:
    """One tick's output.

    Attributes
    ----------
    torques
        τ_act [N m] in the model's joint order, always finite and within limits.
    forces
        ρ [N]; zeros after a failure.
    wrenches
        Per stance foot, the contact wrench [force; moment about the sole origin] [N, N m].
    accelerations
        q̈ (4.7) of the solution.
    solve_time
        QP solve time [s].
    status
        "optimal", or why the fallback was used.
    """

    torques: FloatArray
    forces: FloatArray
    wrenches: dict[str, FloatArray]
    accelerations: FloatArray
    solve_time: float
    status: str


class WbcProblem(NamedTuple):
    """One tick's tasks, QP and the maps they were built from."""

    tasks: list[Task]
    problem: QpProblem
    maps: ContactMaps
    dynamics: InputDynamics


class WholeBodyController:
    """The weighted-QP whole-body controller of chapter 4 for one robot."""

    def __init__(
        self, robot: RobotModel, gains: WbcGains | None = None, backend: str = "daqp"
    ) -> None:
        self.robot = robot
        self.gains = gains or WbcGains()
        self.solver = QpSolver(backend)
        d = robot.description
        margin = d.sole_margin if self.gains.sole_margin is None else self.gains.sole_margin
        corners = np.array(d.sole.corners(margin))
        self.contacts = {
            side: SoleContact(sole_frame_name(d, side), corners, self.gains.friction)
            for side in ("left", "right")
        }
        m = robot.model
        self.limits = MotionLimits.symmetric_velocity(
            m.lowerPositionLimit[7:], m.upperPositionLimit[7:], m.velocityLimit[6:]
        )
        self.posture = robot.reference_configuration[7:].copy()
        g = self.gains
        self._foot_pd = pole_placement_gains(g.foot_poles)  # negative gains, (4.16)
        self._foot_quaternion = QuaternionGains.from_poles(*g.foot_poles)
        self._torso_quaternion = QuaternionGains.from_poles(*g.torso_poles)
        self._posture_pd = pole_placement_gains(g.posture_poles)  # (4.26)
        upper_body = g.upper_body_posture_weight
        if upper_body is None:
            upper_body = robot.description.upper_body_posture_weight
        self._posture_weights = np.where(robot.leg_joints(), g.posture_weight, upper_body)
        self._com_weights = np.repeat([g.com_force_weight, g.com_torque_weight], 3)
        for weights in (self._posture_weights, self._com_weights):
            weights.flags.writeable = False  # shared with every tick's tasks
        self._last_torques = np.zeros(robot.nv - 6)

    def build(self, references: WbcReferences) -> WbcProblem:
        """Return this tick's tasks and QP (call ``robot.update`` first)."""
        robot, g = self.robot, self.gains
        stance = tuple(self.contacts[side] for side in references.stance)
        maps = contact_maps(robot, stance)
        dynamics = input_dynamics(robot, maps)
        n_act, n_rho = dynamics.n_act, maps.generalized.shape[1]
        tasks: list[Task] = []
        angular_momentum = robot.centroidal_matrix[3:] @ robot.v
        com_torque = -g.angular_momentum_gain * angular_momentum  # (4.10), l_ref = 0
        if n_rho:
            tasks.append(
                com_wrench_task(
                    maps.com_wrench,
                    references.external_force,
                    com_torque,
                    n_act,
                    self._com_weights,
                )
            )
        for side, contact in self.contacts.items():
            J, drift = robot.frame_jacobian(contact.frame), robot.frame_drift(contact.frame)
            if side in references.stance:
                desired, weight = np.zeros(6), g.stance_weight
            elif side in references.swing:
                desired = self._foot_acceleration(contact.frame, references.swing[side], J)
                weight = g.swing_weight
            else:
                continue
            tasks.append(acceleration_task(f"{side}_foot", J, drift, desired, dynamics, weight))
        torso = robot.description.torso_frame
        J_torso = robot.frame_jacobian(torso)[3:]
        zeta = from_rotation_matrix(robot.frame_placement(torso).rotation, check=False)
        omega = J_torso @ robot.v
        omega_dot = angular_acceleration_command(
            zeta, omega, references.torso, self._torso_quaternion
        )  # (4.25)
        tasks.append(
            acceleration_task(
                "torso", J_torso, robot.frame_drift(torso)[3:], omega_dot, dynamics, g.torso_weight
            )
        )
        k_p, k_d = self._posture_pd
        q_act, v_act = robot.q[7:], robot.v[6:]
        posture_acceleration = k_p * (q_act - self.posture) + k_d * v_act  # (4.26)
        tasks.append(
            joint_acceleration_task(
                "posture", posture_acceleration, dynamics, self._posture_weights
            )
        )
        regularization = np.concatenate(
            (np.full(n_act, g.torque_regularization), np.full(n_rho, g.force_regularization))
        )  # (4.28)
        limit = robot.torque_limits
        lower = np.concatenate((-limit, np.zeros(n_rho)))
        upper = np.concatenate((limit, np.full(n_rho, g.max_contact_force)))
        bounds = acceleration_bounds(
            q_act, v_act, self.limits, g.joint_limit_poles
        )  # (3.11)–(3.12) on q̈_act = q̈_MB,act + Q_act u
        offset = dynamics.multibody_acceleration[6:]
        a_lower, a_upper = bounds.lower - offset, bounds.upper - offset
        problem = assemble(tasks, regularization, lower, upper, dynamics.Q[6:], a_lower, a_upper)
        return WbcProblem(tasks, problem, maps, dynamics)

    def solve(self, references: WbcReferences) -> WbcResult:
        """Return the torques for the robot's current state (call ``robot.update`` first)."""
        robot = self.robot
        _, problem, maps, dynamics = self.build(references)
        n_act, n_rho = dynamics.n_act, maps.generalized.shape[1]
        limit = robot.torque_limits
        solution = self.solver.solve(problem)
        if solution.u is None:
            return WbcResult(
                np.clip(self._last_torques, -limit, limit),
                np.zeros(n_rho),
                {},
                dynamics.multibody_acceleration,
                solution.solve_time,
                f"fallback: {solution.status}",
            )
        u = solution.u
        self._last_torques = u[:n_act].copy()
        wrenches, start = {}, n_act
        for side, basis in zip(references.stance, maps.sole_wrenches, strict=True):
            wrenches[side] = basis @ u[start : start + basis.shape[1]]
            start += basis.shape[1]
        qdd = dynamics.multibody_acceleration + dynamics.Q @ u
        return WbcResult(u[:n_act], u[n_act:], wrenches, qdd, solution.solve_time, solution.status)

    def _foot_acceleration(self, frame: str, target: FootTarget, J: FloatArray) -> FloatArray:
        """Return the desired hybrid foot acceleration (4.16)–(4.17), (4.20)."""
        robot = self.robot
        placement = robot.frame_placement(frame)
        velocity = J @ robot.v
        k_p, k_d = self._foot_pd
        linear = (
            target.acceleration
            + k_p * (placement.translation - target.position)
            + k_d * (velocity[:3] - target.velocity)
        )  # (4.16)
        zeta = from_rotation_matrix(placement.rotation, check=False)
        angular = angular_acceleration_command(
            zeta, velocity[3:], target.orientation, self._foot_quaternion
        )  # (4.17)
        return np.concatenate((linear, angular))
