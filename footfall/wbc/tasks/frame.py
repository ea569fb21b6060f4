"""A frame task for any frame by name: feet, hands, torso (thesis (4.14)–(4.25)).

The frame's hybrid acceleration (origin's linear acceleration, angular acceleration, world
axes) a = J q̈ + J̇v follows a reference by PD control with gains from pole placement
(Sec. 3.2): linearly (4.16)

    ẍ_des = ẍ_ref + k_p (x − x_ref) + k_d (ẋ − ẋ_ref)      (k_p, k_d < 0),

and in orientation by quaternion tracking (3.31)–(3.38), ω̇_des by (3.42), which is (4.17)
for a foot and (4.25) for the torso. The rows are those of :func:`acceleration_rows` (4.21),
(4.24). A task may control all six rows (a swing foot), the position only (a hand reaching
a point) or the orientation only (the torso, (4.22)–(4.25)).

The reference is a frozen :class:`FrameReference`, replaced each tick; without one the
task is inactive. A frame in contact is held by its contact's rows instead
(:meth:`footfall.wbc.SoleContact.rows`): whoever sets the references leaves it unset then.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._typing import FloatArray
from footfall.math import QuaternionGains, QuaternionPoint, pole_placement_gains
from footfall.robot.model import RobotModel
from footfall.wbc.tasks.base import (
    Task,
    TaskContext,
    TaskRows,
    acceleration_rows,
    task_weights,
)


class FrameAxes(Enum):
    """Which rows of a frame's hybrid acceleration a frame task controls."""

    POSE = slice(0, 6)
    """Position and orientation (6 rows, linear first)."""
    POSITION = slice(0, 3)
    """The origin's position (3 rows)."""
    ORIENTATION = slice(3, 6)
    """The orientation (3 rows)."""


@dataclass(frozen=True)
class FrameReference:
    """A frame's reference at one instant (world).

    Attributes
    ----------
    position
        Of the frame origin [m], shape (3,); None for an orientation task.
    velocity, acceleration
        [m/s], [m/s²], shape (3,); None: zero.
    orientation
        Unit quaternion [η, ε] with its rates; None for a position task.
    """

    position: FloatArray | None = None
    velocity: FloatArray | None = None
    acceleration: FloatArray | None = None
    orientation: QuaternionPoint | None = None


class FrameTask(Task):
    """Track a :class:`FrameReference` with one frame (4.14)–(4.25).

    Parameters
    ----------
    frame
        The frame's name in the robot model.
    weight
        Per unit of input change (:mod:`footfall.wbc.tasks.base`), a scalar or one per row.
    poles
        Closed-loop poles [1/s] of the position and orientation errors (both negative).
    axes
        The rows it controls.
    name
        For logs; default: the frame's.

    Attributes
    ----------
    reference
        Set each tick; None: inactive.

    Raises
    ------
    ShapeMismatchError, NonFiniteValueError, InvalidGainError
        A weight vector of another length than the rows, NaN or a negative weight (also
        when set later).
    """

    def __init__(
        self,
        frame: str,
        weight: npt.ArrayLike,
        poles: tuple[float, float],
        axes: FrameAxes = FrameAxes.POSE,
        name: str | None = None,
    ) -> None:
        self.name = frame if name is None else name
        self.frame = frame
        self._axes = axes
        self._rows = axes.value.start, axes.value.stop - axes.value.start  # first, count
        self.weight = weight
        k_p, k_d = pole_placement_gains(poles)  # negative gains, (4.16)
        quaternion = QuaternionGains.from_poles(*poles)
        self._gains = np.array([k_p, k_d, quaternion.stiffness, quaternion.damping])
        self.reference: FrameReference | None = None

    @property
    def axes(self) -> FrameAxes:
        """The rows it controls."""
        return self._axes

    @property
    def weight(self) -> FloatArray:
        """The weight of each row it controls (read-only); set a scalar or one per row."""
        return self._weights

    @weight.setter
    def weight(self, weight: npt.ArrayLike) -> None:
        weights = task_weights(weight, self._rows[1]).copy()
        weights.flags.writeable = False  # checked once, read by every tick
        self._weights = weights

    def rows(self, context: TaskContext) -> TaskRows | None:
        """Return the rows (4.21)/(4.24) towards the reference, or None without one.

        Raises
        ------
        InvalidInputError
            The reference lacks the position or orientation the task controls.
        ShapeMismatchError, NonFiniteValueError, NotUnitQuaternionError
            A part of the reference that is no finite 3-vector or quaternion point.
        """
        desired = self._desired(context.robot)
        if desired is None:
            return None
        robot, axes = context.robot, self.axes.value
        J, drift = robot.frame_jacobian(self.frame)[axes], robot.frame_drift(self.frame)[axes]
        return acceleration_rows(self.name, J, drift, desired, context.dynamics, self.weight)

    def add_rows(self, context: TaskContext, qp: _core.WholeBodyQp) -> bool:
        """Add the rows of :meth:`rows` to the compiled QP, which forms them from the frame.

        The core reads and checks the reference (raises as :meth:`rows`).
        """
        reference = self.reference
        if reference is None:
            return False
        first, count = self._rows
        qp.add_frame_task(
            context.robot.frame_id(self.frame),
            first,
            count,
            reference,
            self._gains,
            self._weights,
            self.name,
        )
        return True

    def _desired(self, robot: RobotModel) -> FloatArray | None:
        """Return the desired acceleration of the rows controlled; None without a reference."""
        reference = self.reference
        if reference is None:
            return None
        placement = robot.frame_placement(self.frame)
        velocity = robot.frame_jacobian(self.frame) @ robot.v
        return _core.frame_task_acceleration(
            placement.rotation,
            placement.translation,
            velocity,
            *self._rows,
            reference,
            self._gains,
            self.name,
        )  # (4.16), (4.17), (4.25)
