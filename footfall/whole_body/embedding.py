"""One embedding of any reduced-model controller in the whole-body QP (thesis Sec. 5.4.2).

Each tick (after ``RobotModel.update``), :meth:`WholeBodyEmbedding.update`

1. asks the reduced controller for its :class:`~footfall.whole_body.BodyCommand`, feeding
   it the contact force applied since the last tick: measured (force sensors in the feet)
   or, without a measurement, the contact force the QP asked for last tick; with the
   measured force on each foot, also each foot's sole and force
   (:class:`~footfall.whole_body.FootMeasurement`);
2. maps the feet (:class:`~footfall.footsteps.Side`) to the robot's sole frames by name
   (``sole_frame_name`` of its description): a foot in stance is an active contact (its
   zero-acceleration rows at the stance weight, footnote 4 of chapter 4); a swinging foot
   follows a :class:`~footfall.whole_body.SwingTrajectory` (4.14)–(4.17), planned from
   where the foot is when a new swing goal appears and re-targeted (and re-timed) while
   the goal moves, until it freezes shortly before touchdown, which the reduced
   controller is told when it asks to be;
3. turns the torso towards the commanded heading over each new swing, keeping its
   orientation relative to the heading (a quaternion spline, tracked by (4.25));
4. sets frame targets (hands, a foot lifted by a script, the torso) on the frame tasks of
   those frames, and the CoM wrench task's F_ext,des;
5. solves the whole-body QP (:mod:`footfall.wbc`) for the active contacts, the vertical
   part of the reduced controller's estimate of the unknown force on the CoM in its
   equations of motion (:func:`missing_weight`).

It knows no gait: walking, balance and running are adapters
(:class:`~footfall.whole_body.ReducedController`) in files of their own.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Generic, NamedTuple, TypeVar

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.centroidal import ComState
from footfall.errors import InvalidInputError
from footfall.footsteps import SIDES, Side, Terrain
from footfall.math import QuaternionPoint, QuaternionSpline, from_rotation_matrix, multiply
from footfall.robot import RobotModel
from footfall.robot.model import sole_frame_name
from footfall.wbc import (
    FrameReference,
    FrameTask,
    QpSolver,
    SolveStatus,
    StandardWbc,
    Task,
    WbcGains,
    WbcResult,
    standard_controller,
)
from footfall.whole_body.command import (
    BodyCommand,
    FootMeasurement,
    ReducedController,
    SwingGoal,
)
from footfall.whole_body.swing import SwingTrajectory, heading, yaw_quaternion

Reduced = TypeVar("Reduced", bound=ReducedController)


def missing_weight(force_estimate: FloatArray | None) -> FloatArray | None:
    """Return the part of an estimated force F̂ [N] the QP's model takes as weight.

    The vertical part: weight the model lacks (a robot heavier than its model, a payload)
    pulls on the bodies as gravity does, which the QP spreads over them by mass (J_comᵀ F,
    :mod:`footfall.wbc.dynamics`). A horizontal force acts at a point the observer cannot
    know: a push on the pelvis (``lean``), spread over the legs too, had the QP squeeze the
    feet apart until the lighter one slid (CHANGELOG). The whole of F̂ is fed forward in
    F_ext,des either way (5.86). None: no estimate.
    """
    if force_estimate is None:
        return None
    return np.array([0.0, 0.0, force_estimate[2]])


class _Swing(NamedTuple):
    """A swinging foot's footstep, its trajectory and the goal that it meets (or None)."""

    step: int
    trajectory: SwingTrajectory
    reached: SwingGoal | None


@dataclass(frozen=True)
class BodyTick:
    """One tick of the whole body: the command, what it became and the QP result.

    Attributes
    ----------
    command
        The reduced controller's command.
    stance
        Feet in contact (their soles the active contacts).
    references
        The frame references used, by frame name: swinging feet, torso, frame targets.
    result
        The whole-body QP's torques, forces, wrenches (by sole frame) and status.
    """

    command: BodyCommand
    stance: tuple[Side, ...]
    references: dict[str, FrameReference]
    result: WbcResult


class WholeBodyEmbedding(Generic[Reduced]):
    """A reduced-model controller driving a robot through the whole-body QP.

    Parameters
    ----------
    robot
        The controller's model; its state must be current (``robot.update``) when the
        embedding is built and before each :meth:`update`.
    reduced
        The reduced-model controller (reachable as ``reduced``, e.g. for its plan).
    gains, solver
        Whole-body controller weights and QP backend name
        (:func:`~footfall.wbc.standard_controller`).
    terrain
        Ground for the swings' clearance (None: flat).
    clearance
        Swing height above the higher of lift-off and touchdown [m].
    extra_tasks
        Tasks beyond the standard ones (a hand's frame task, say); frame tasks among them
        take ``frame_targets`` of their frame.

    Raises
    ------
    InvalidInputError
        An extra frame task on a frame that has one (a sole, the torso, another extra).
    """

    def __init__(
        self,
        robot: RobotModel,
        reduced: Reduced,
        gains: WbcGains | None = None,
        solver: str | QpSolver = "daqp",
        *,
        terrain: Terrain | None = None,
        clearance: float = 0.05,
        extra_tasks: Sequence[Task] = (),
    ) -> None:
        self.robot = robot
        self.reduced = reduced
        self.wbc: StandardWbc = standard_controller(robot, gains, solver, extra_tasks)
        self.terrain = terrain
        self.clearance = clearance
        description = robot.description
        self._soles = {side: sole_frame_name(description, side.value) for side in Side}
        self._stance_soles: dict[tuple[Side, ...], tuple[str, ...]] = {}
        self._sole_corners = np.array(description.sole.corners())
        self._frame_tasks: dict[str, FrameTask] = {
            **self.wbc.feet,
            description.torso_frame: self.wbc.torso,
        }
        for task in extra_tasks:
            if isinstance(task, FrameTask):
                if task.frame in self._frame_tasks:  # two tasks, one reference: refuse
                    raise InvalidInputError(f"the frame {task.frame!r} has a frame task already")
                self._frame_tasks[task.frame] = task
        self._swings: dict[Side, _Swing] = {}  # per swinging foot
        rotation = robot.frame_placement(description.torso_frame).rotation
        torso = from_rotation_matrix(rotation)
        start = reduced.initial_heading
        self._torso_upright = multiply(
            yaw_quaternion(-(heading(rotation) if start is None else start)), torso
        )  # the torso's orientation relative to the heading
        self._torso: QuaternionSpline | QuaternionPoint
        if start is None:  # hold the torso as it is
            self._torso = QuaternionPoint(torso, np.zeros(4), np.zeros(4))
        else:  # held until the first swing re-plans it
            still = self._torso_quaternion(start)
            self._torso = QuaternionSpline([-2.0, -1.0], [still, still])
        self._torso_held: FrameReference | None = None  # the torso task's last reference
        self._commanded_force: FloatArray | None = None

    def update(
        self,
        t: float,
        measured_contact_force: npt.ArrayLike | None = None,
        measured_foot_forces: Mapping[Side, FloatArray] | None = None,
    ) -> BodyTick:
        """Return the torques and everything that led to them for time ``t`` [s].

        ``measured_contact_force`` [N] is the total ground reaction force since the last
        update; without it the reduced controller is fed the contact forces the last QP
        solution asked for. With ``measured_foot_forces`` [N], the ground's force on each
        foot, the reduced controller is told each foot's sole and force (a runner senses
        its touch-downs).

        Raises
        ------
        InvalidInputError
            A frame target names a frame that has no frame task, or the stance a foot that
            is no :class:`~footfall.footsteps.Side`.
        """
        robot = self.robot
        com = ComState.unchecked(robot.com, robot.com_velocity)  # the model's own arrays
        applied = (
            self._commanded_force
            if measured_contact_force is None
            else as_array(measured_contact_force, "measured_contact_force", (3,))
        )
        feet = None
        if measured_foot_forces is not None:
            feet = {}
            for side, force in measured_foot_forces.items():
                sole = robot.frame_placement(self._soles[side])
                feet[side] = FootMeasurement(sole.translation, heading(sole.rotation), force)
        command = self.reduced.update(t, com, applied, feet)
        references: dict[str, FrameReference] = {}
        for side in SIDES:
            goal = command.swing.get(side)
            if goal is None or side in command.stance:
                self._swings.pop(side, None)
                continue
            references[self._soles[side]] = self._swing(t, side, goal, command.heading).reference(t)
        references[robot.description.torso_frame] = self._torso_reference(t)
        if command.frame_targets:
            unknown = command.frame_targets.keys() - self._frame_tasks.keys()
            if unknown:
                raise InvalidInputError(f"no frame task for the targets of {sorted(unknown)}")
            references.update(command.frame_targets)
        for frame, task in self._frame_tasks.items():
            task.reference = references.get(frame)
        self.wbc.com_wrench.external_force = command.external_force
        result = self.wbc.controller.solve(
            self._active(command.stance), missing_weight(command.force_estimate)
        )
        if result.status is SolveStatus.OPTIMAL:  # after a failure the last one stands
            self._commanded_force = result.contact_force
        return BodyTick(command, command.stance, references, result)

    def _active(self, stance: Sequence[Side]) -> tuple[str, ...]:
        """Return the sole frames of the feet in ``stance`` (each stance's once, then kept)."""
        if type(stance) is not tuple:  # a list, say: kept by its (hashable) tuple
            stance = tuple(stance)
        active = self._stance_soles.get(stance)
        if active is None:
            strangers = [side for side in stance if side not in self._soles]
            if strangers:
                raise InvalidInputError(
                    f"unknown feet {strangers} in the stance; the feet are {list(Side)}"
                )
            active = self._stance_soles[stance] = tuple(self._soles[side] for side in stance)
        return active

    def _swing(
        self, t: float, side: Side, goal: SwingGoal, heading_yaw: float | None
    ) -> SwingTrajectory:
        """Return the swing of ``side``: planned for a new goal, re-targeted as it moves."""
        planned = self._swings.get(side)
        reached: SwingGoal | None = goal  # the goal the trajectory meets, kept for next tick
        if planned is not None and planned.reached is goal:  # met last tick (goals are frozen)
            trajectory = planned.trajectory
        elif planned is None or planned.step != goal.step:
            placement = self.robot.frame_placement(self._soles[side])
            swing = (
                placement.translation,
                heading(placement.rotation),
                goal.target,
                goal.yaw,
                t,
                goal.touchdown_time - t,
                self.clearance,
            )
            speed = goal.touchdown_speed
            try:
                trajectory = SwingTrajectory.plan(
                    *swing, self.terrain, self._sole_corners, touchdown_speed=speed
                )
            except InvalidInputError:  # no apex clears the terrain: the plain profile
                trajectory = SwingTrajectory.plan(*swing, touchdown_speed=speed)
            if heading_yaw is not None:
                self._torso = QuaternionSpline(
                    [t, goal.touchdown_time],
                    [self._torso_at(t).zeta, self._torso_quaternion(heading_yaw)],
                )
        else:
            trajectory = planned.trajectory
            if (
                float(np.linalg.norm(trajectory.target - goal.target)) > 1e-4
                or abs(trajectory.end_time - goal.touchdown_time) > 1e-3
            ):
                trajectory = trajectory.retarget(
                    t, goal.target, goal.touchdown_time, goal.max_acceleration
                )
                reached = None  # part-way or frozen, perhaps: compared again next tick
        if goal.report_frozen and trajectory.is_frozen(t):
            self.reduced.swing_target_frozen(side, trajectory.target)  # where it will land
        self._swings[side] = _Swing(goal.step, trajectory, reached)
        return trajectory

    def _torso_at(self, t: float) -> QuaternionPoint:
        """Return the torso's orientation reference at ``t`` [s]."""
        if isinstance(self._torso, QuaternionPoint):
            return self._torso
        point = self._torso.evaluate(t)
        if t >= self._torso.end_time:  # at rest from here on: held as the point
            self._torso = point
        return point

    def _torso_reference(self, t: float) -> FrameReference:
        """Return the torso task's reference at ``t`` [s] (the same object while at rest)."""
        point = self._torso_at(t)
        if self._torso_held is None or self._torso_held.orientation is not point:
            self._torso_held = FrameReference(orientation=point)
        return self._torso_held

    def _torso_quaternion(self, yaw: float) -> FloatArray:
        """Return the torso orientation that faces ``yaw`` [rad], upright as at the start."""
        return multiply(yaw_quaternion(yaw), self._torso_upright)
