"""The posture task (thesis (4.26)–(4.27)).

The actuated joints follow a reference posture q_act,ref by PD control with gains from pole
placement (Sec. 3.2), q̈_act,des = k_p (q_act − q_act,ref) + k_d q̇_act (4.26) with
k_p, k_d < 0, as rows S_post q̈ = q̈_act,des (4.27). Its weights are per joint and per
squared joint acceleration error [1/(rad/s²)²], so that legs and upper body can differ.
"""

from __future__ import annotations

import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.math import pole_placement_gains
from footfall.robot.model import RobotModel
from footfall.wbc.tasks.base import (
    Task,
    TaskContext,
    TaskRows,
    joint_acceleration_rows,
    task_weights,
)


class PostureTask(Task):
    """Hold the joints at a reference posture (4.26)–(4.27).

    Parameters
    ----------
    reference
        q_act,ref [rad], shape (n_act,), in the model's joint order (copied).
    weights
        Per joint [1/(rad/s²)²], a scalar or shape (n_act,).
    poles
        Closed-loop poles [1/s] of each joint's error (both negative).
    name
        For logs.

    Attributes
    ----------
    reference
        q_act,ref [rad]; its entries may be changed (say, a joint's target beyond its limit).
    """

    def __init__(
        self,
        reference: npt.ArrayLike,
        weights: npt.ArrayLike,
        poles: tuple[float, float],
        name: str = "posture",
    ) -> None:
        self.name = name
        self.reference = as_array(reference, "posture reference", (None,)).copy()
        self.weights = task_weights(weights, self.reference.size)
        self.weights.flags.writeable = False  # shared with every tick's rows
        k_p, k_d = pole_placement_gains(poles)  # (4.26)
        self._pd = float(k_p), float(k_d)

    def rows(self, context: TaskContext) -> TaskRows:
        """Return the rows of (4.27); the posture task is always active."""
        return joint_acceleration_rows(
            self.name, self._desired(context.robot), context.dynamics, self.weights
        )

    def add_rows(self, context: TaskContext, qp: _core.WholeBodyQp) -> bool:
        """Add the rows of :meth:`rows` to the compiled QP, which holds Q."""
        k_p, k_d = self._pd
        qp.add_posture_task(self.reference, k_p, k_d, self.weights)
        return True

    def _desired(self, robot: RobotModel) -> FloatArray:
        """Return q̈_act,des [rad/s²] of (4.26)."""
        k_p, k_d = self._pd
        return _core.posture_acceleration(robot.q[7:], robot.v[6:], self.reference, k_p, k_d)
