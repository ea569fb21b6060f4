"""DCM walking embedded in the whole-body QP controller (thesis Sec. 5.4.2).

Each 1 ms tick (after ``RobotModel.update``), :meth:`WholeBodyWalker.update`

1. asks the DCM walking controller (chapter 5) for F_ext,des, the support and the
   footholds, feeding its disturbance observer the measured ground reaction force (or,
   without a measurement, the contact force the QP asked for last tick);
2. runs the walking state machine: a foot whose footstep has left the support swings to
   the next footstep of its side along a :class:`SwingTrajectory` (4.14)–(4.17) that
   follows that footstep's (possibly adjusted) target until shortly before touchdown,
   when the target is fixed where the foot will land; a foot in the support is a stance
   contact (zero acceleration at the high stance weight, footnote 4);
3. turns the torso towards the mean yaw of the feet, smoothly over each swing;
4. solves the whole-body QP (chapter 4) with the CoM wrench task driven by F_ext,des,
   angular momentum regulation, posture and regularization.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.centroidal import CentroidalCommand, ComState
from footfall.errors import InvalidInputError
from footfall.footsteps import Footstep, Gait, Side, Terrain
from footfall.locomotion.swing import SwingTrajectory, heading, yaw_quaternion
from footfall.math import QuaternionSpline, from_rotation_matrix, multiply
from footfall.robot import RobotModel
from footfall.robot.model import sole_frame_name
from footfall.walking import WalkingController, WalkingParameters
from footfall.wbc import FootTarget, WbcGains, WbcReferences, WbcResult, WholeBodyController

SIDES = (Side.LEFT, Side.RIGHT)


def mean_yaw(a: float, b: float) -> float:
    """Return the yaw [rad] halfway between yaws ``a`` and ``b`` the short way round."""
    return float(np.arctan2(np.sin(a) + np.sin(b), np.cos(a) + np.cos(b)))


@dataclass(frozen=True)
class WalkerTick:
    """One tick of whole-body walking: the DCM command, the contacts and the QP result."""

    command: CentroidalCommand
    stance: tuple[str, ...]
    swing: dict[str, FootTarget]
    result: WbcResult


class WholeBodyWalker:
    """A robot walking a footstep plan with DCM control in the whole-body QP.

    Parameters
    ----------
    robot
        The controller's model; its state must be current (``robot.update``) when the
        walker is built and before each :meth:`update`.
    footsteps
        The plan: sole centres on the ground [m], yaws, touchdown times; the first two are
        the feet where they stand.
    gait
        Transition phases of the eCMP (finite feet: double support and heel-to-toe).
    parameters
        The DCM controller's model and gains (mass: the robot's).
    terrain
        Ground for adjusted footholds and for the swings' clearance.
    clearance
        Swing height above the higher of lift-off and touchdown [m].
    wbc_gains, backend
        Whole-body controller weights and QP solver.
    """

    def __init__(
        self,
        robot: RobotModel,
        footsteps: tuple[Footstep, ...],
        gait: Gait,
        parameters: WalkingParameters,
        terrain: Terrain | None = None,
        clearance: float = 0.05,
        wbc_gains: WbcGains | None = None,
        backend: str = "daqp",
    ) -> None:
        self.robot = robot
        self.footsteps = footsteps
        self.walking = WalkingController(
            footsteps, gait, parameters, terrain, initial_velocity=robot.com_velocity
        )
        self.wbc = WholeBodyController(robot, wbc_gains, backend)
        self.clearance = clearance
        self.terrain = terrain
        self._sole_corners = np.array(robot.description.sole.corners())
        self._frames = {side: sole_frame_name(robot.description, side.value) for side in SIDES}
        self._swings: dict[Side, tuple[int, SwingTrajectory]] = {}
        torso = robot.frame_placement(robot.description.torso_frame).rotation
        yaw = mean_yaw(footsteps[0].yaw, footsteps[1].yaw)
        self._torso_upright = multiply(
            yaw_quaternion(-yaw), from_rotation_matrix(torso)
        )  # the torso's orientation relative to the heading
        still = self._torso_quaternion(yaw)  # held until the first swing re-plans it
        self._torso = QuaternionSpline([-2.0, -1.0], [still, still])
        self._commanded_force: FloatArray | None = None

    def update(self, t: float, measured_contact_force: npt.ArrayLike | None = None) -> WalkerTick:
        """Return the torques and everything that led to them for time ``t`` [s].

        ``measured_contact_force`` [N] is the total ground reaction force since the last
        update (force sensors in the feet) for the disturbance observer; without it the
        observer takes the contact forces the last QP solution asked for.
        """
        robot = self.robot
        com = ComState(robot.com, robot.com_velocity)
        applied = (
            self._commanded_force
            if measured_contact_force is None
            else as_array(measured_contact_force, "measured_contact_force", (3,))
        )
        command = self.walking.update(t, com, applied)
        in_support = {self.footsteps[i].side for i in command.support}
        swing: dict[str, FootTarget] = {}
        for side in SIDES:
            if side in in_support:
                self._swings.pop(side, None)
                continue
            trajectory = self._swing(t, side, command)
            if trajectory is not None:
                reference = trajectory.reference(t)
                swing[side.value] = FootTarget(
                    reference.position,
                    reference.velocity,
                    reference.acceleration,
                    reference.orientation,
                )
        stance = tuple(side.value for side in SIDES if side in in_support)
        references = WbcReferences(command.external_force, stance, swing, self._torso.evaluate(t))
        result = self.wbc.solve(references)
        if result.wrenches:  # after a QP failure the last commanded force stands
            self._commanded_force = np.sum([w[:3] for w in result.wrenches.values()], axis=0)
        return WalkerTick(command, stance, swing, result)

    def _swing(self, t: float, side: Side, command: CentroidalCommand) -> SwingTrajectory | None:
        """Return the swing of ``side``: planned at lift-off, re-targeted as its target moves."""
        index = next(
            (
                k
                for k in range(self.walking.placed_count, len(self.footsteps))
                if self.footsteps[k].side is side
            ),
            None,
        )
        if index is None:
            return None  # no later footstep of this foot
        target = command.footholds[index]
        planned = self._swings.get(side)
        if planned is None or planned[0] != index:
            placement = self.robot.frame_placement(self._frames[side])
            start_yaw = heading(placement.rotation)
            footstep = self.footsteps[index]
            swing = (
                placement.translation,
                start_yaw,
                target,
                footstep.yaw,
                t,
                footstep.touchdown_time - t,
                self.clearance,
            )
            try:
                trajectory = SwingTrajectory.plan(*swing, self.terrain, self._sole_corners)
            except InvalidInputError:  # no apex clears the terrain: the plain profile
                trajectory = SwingTrajectory.plan(*swing)
            stance = self.footsteps[index - 1]  # the other foot, standing meanwhile
            yaw = mean_yaw(stance.yaw, footstep.yaw)
            self._torso = QuaternionSpline(
                [t, footstep.touchdown_time],
                [self._torso.evaluate(t).zeta, self._torso_quaternion(yaw)],
            )
        else:
            trajectory = planned[1]
            if float(np.linalg.norm(trajectory.target - target)) > 1e-4:
                trajectory = trajectory.retarget(t, target)
        if trajectory.is_frozen(t) and index == self.walking.placed_count:
            self.walking.fix_next_foothold(trajectory.target)  # where the foot will land
        self._swings[side] = (index, trajectory)
        return trajectory

    def _torso_quaternion(self, yaw: float) -> FloatArray:
        return multiply(yaw_quaternion(yaw), self._torso_upright)
