"""DCM walking as a reduced controller of the whole-body embedding (thesis Sec. 5.4.2).

:class:`WalkingAdapter` turns the DCM walking controller's :class:`CentroidalCommand`
into a :class:`~footfall.whole_body.BodyCommand`: the feet of the footsteps in the support
stand; a foot whose footstep has left the support swings to the next footstep of its side,
at that footstep's (possibly adjusted) foothold, yaw and touchdown time; the torso turns
to the mean yaw of the standing foot and that footstep over the swing. When the swing of
the next footstep to be placed can no longer follow its target, the walking controller
fixes that foothold where the foot will land (step adjustment leaves it alone then). The
plan's internals (placed footsteps, their sides) stay here and in :mod:`footfall.walking`.

A swing follows a moving target only within a bound on the horizontal acceleration that
the move asks of it (:data:`SWING_ACCELERATION` by default): late in a swing the leg's
reaction to a large re-plan reaches the CoM, and step adjustment answers the DCM error
that this makes by moving the target further. Beyond the bound the foot lands part-way,
and the next step absorbs the rest.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from footfall._typing import FloatArray
from footfall.centroidal import CentroidalCommand, ComState
from footfall.errors import InvalidInputError
from footfall.footsteps import SIDES, Footstep, Gait, Side, Terrain
from footfall.robot import RobotModel
from footfall.walking import WalkingController, WalkingParameters
from footfall.wbc import QpSolver, WbcGains
from footfall.whole_body.command import BodyCommand, FootMeasurement, SwingGoal
from footfall.whole_body.embedding import WholeBodyEmbedding

SWING_ACCELERATION = 15.0
"""Default bound on a swing's re-planned horizontal acceleration [m/s²]: about the peak of
a 20 cm step's own swing (5.77 × 0.4 m / (0.4 s)², a quintic over twice the step length
in a 0.4 s single support), which its leg gives anyway."""


def mean_yaw(a: float, b: float) -> float:
    """Return the yaw [rad] halfway between yaws ``a`` and ``b`` the short way round."""
    return float(np.arctan2(np.sin(a) + np.sin(b), np.cos(a) + np.cos(b)))


class _Feet(NamedTuple):
    """The stance, swing goals and torso yaw of one support and set of footholds."""

    key: tuple[tuple[int, ...], int]  # the support's footsteps, the placed count
    footholds: FloatArray  # the command's array (a moved foothold makes a new one)
    stance: tuple[Side, ...]
    swing: dict[Side, SwingGoal]
    heading: float | None


class WalkingAdapter:
    """DCM walking over a footstep plan, as a :class:`~footfall.whole_body.ReducedController`.

    Parameters
    ----------
    walking
        The DCM walking controller (reachable as ``walking``: footholds, planner).
    swing_acceleration
        Bound [m/s²] on the horizontal acceleration a moving target may ask of a swing
        (:attr:`SwingGoal.max_acceleration`); infinite: swings follow every move.

    Raises
    ------
    InvalidInputError
        A negative or NaN ``swing_acceleration``.
    """

    def __init__(
        self, walking: WalkingController, swing_acceleration: float = SWING_ACCELERATION
    ) -> None:
        if not swing_acceleration >= 0.0:
            raise InvalidInputError(
                f"swing_acceleration must be >= 0 m/s², got {swing_acceleration}"
            )
        self.walking = walking
        self.swing_acceleration = float(swing_acceleration)
        self.footsteps: tuple[Footstep, ...] = walking.planned
        first, second = self.footsteps[:2]
        self.initial_heading: float | None = mean_yaw(first.yaw, second.yaw)
        self._feet: _Feet | None = None  # the last support's, see update

    def update(
        self,
        t: float,
        com: ComState,
        applied_force: npt.ArrayLike | None,
        feet: Mapping[Side, FootMeasurement] | None = None,
    ) -> BodyCommand:
        """Return the walking command at time ``t`` [s] (see the module docstring)."""
        command = self.walking.update(t, com, applied_force)
        key = (command.support, self.walking.placed_count)
        formed = self._feet
        if formed is None or formed.key != key or formed.footholds is not command.footholds:
            # The stance and the swings change with the support, a placed footstep or a moved
            # foothold (a new array of footholds): formed then, shared by the ticks between.
            formed = self._feet = _Feet(key, command.footholds, *self._stance_and_swings(command))
        return BodyCommand(
            command.external_force,
            formed.stance,
            command,
            formed.swing,
            heading=formed.heading,
            force_estimate=command.force_estimate,
        )

    def _stance_and_swings(
        self, command: CentroidalCommand
    ) -> tuple[tuple[Side, ...], dict[Side, SwingGoal], float | None]:
        """Return the feet in support, the swing goals of the others and the torso's yaw."""
        in_support = {self.footsteps[i].side for i in command.support}
        placed = self.walking.placed_count
        swing: dict[Side, SwingGoal] = {}
        heading = None
        for side in SIDES:
            if side in in_support:
                continue
            index = next(
                (k for k in range(placed, len(self.footsteps)) if self.footsteps[k].side is side),
                None,
            )
            if index is None:
                continue  # no later footstep of this foot
            footstep = self.footsteps[index]
            swing[side] = SwingGoal(
                command.footholds[index],
                footstep.yaw,
                footstep.touchdown_time,
                index,
                report_frozen=index == placed,
                max_acceleration=self.swing_acceleration,
            )
            heading = mean_yaw(self.footsteps[index - 1].yaw, footstep.yaw)  # with the one before
        return tuple(side for side in SIDES if side in in_support), swing, heading

    def swing_target_frozen(self, side: Side, position: FloatArray) -> None:
        """Fix the next foothold where its swing foot will land."""
        self.walking.fix_next_foothold(position)


def walking_embedding(
    robot: RobotModel,
    footsteps: tuple[Footstep, ...],
    gait: Gait,
    parameters: WalkingParameters,
    terrain: Terrain | None = None,
    clearance: float = 0.05,
    wbc_gains: WbcGains | None = None,
    solver: str | QpSolver = "daqp",
    swing_acceleration: float = SWING_ACCELERATION,
) -> WholeBodyEmbedding[WalkingAdapter]:
    """Return a robot walking a footstep plan with DCM control in the whole-body QP.

    ``robot``'s state must be current. ``footsteps`` are sole centres on the ground [m],
    yaws and touchdown times, the first two the feet where they stand; ``gait`` gives the
    eCMP's transition phases, ``parameters`` the DCM controller's model and gains (mass:
    the robot's); ``terrain`` is the ground for adjusted footholds and the swings'
    clearance; ``clearance`` the swing height above the higher of lift-off and touchdown [m];
    ``swing_acceleration`` the bound on a moving target's re-plan [m/s²] (:class:`WalkingAdapter`).
    """
    walking = WalkingController(
        footsteps, gait, parameters, terrain, initial_velocity=robot.com_velocity
    )
    return WholeBodyEmbedding(
        robot,
        WalkingAdapter(walking, swing_acceleration),
        wbc_gains,
        solver,
        terrain=terrain,
        clearance=clearance,
    )
