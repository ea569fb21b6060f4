"""The CoM wrench task with angular momentum regulation (thesis (4.9)–(4.13)).

The net contact wrench about the CoM is linear in the force magnitudes ρ: ^comA_ρ ρ (4.12).
The task asks it to equal [F_ext,des; τ_com,des] (4.11), (4.13): the desired external force
F_ext,des [N] that a reduced-model controller commands (walking (5.63), running (6.45), a
balance law), and the CoM torque that regulates the centroidal angular momentum L towards
zero, τ_com,des = −k_h,l L (4.9)–(4.10) with L_ref = 0:

    D = [0, ^comA_ρ],    d_des = [F_ext,des; −k_h,l L].

Without contacts there is no force to shape: the task is inactive.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.robot.model import RobotModel
from footfall.wbc.tasks.base import Task, TaskContext, TaskRows, task_weights


class ComWrenchTask(Task):
    """Track F_ext,des with the contact forces and damp the angular momentum (4.9)–(4.13).

    Parameters
    ----------
    force_weight
        Weight of each force row [1/N²].
    torque_weight
        Weight of each CoM-torque row [1/(N m)²].
    angular_momentum_gain
        k_h,l [1/s] of (4.10).
    name
        For logs.

    Attributes
    ----------
    external_force
        F_ext,des [N], shape (3,), set each tick; None (the start): inactive.
    """

    def __init__(
        self,
        force_weight: float,
        torque_weight: float,
        angular_momentum_gain: float,
        name: str = "com_wrench",
    ) -> None:
        self.name = name
        self.angular_momentum_gain = angular_momentum_gain
        self.weights = task_weights(np.repeat([force_weight, torque_weight], 3), 6)
        self.weights.flags.writeable = False  # shared with every tick's rows
        self.external_force: npt.ArrayLike | None = None

    def rows(self, context: TaskContext) -> TaskRows | None:
        """Return the rows of (4.11), or None without contacts or without a force."""
        com_wrench = context.maps.com_wrench
        force = self.external_force
        if force is None or not com_wrench.shape[1]:
            return None
        D = np.hstack((np.zeros((6, context.dynamics.n_act)), com_wrench))
        return TaskRows(self.name, D, self._desired(context.robot, force), self.weights)

    def add_rows(self, context: TaskContext, qp: _core.WholeBodyQp) -> bool:
        """Add the rows of :meth:`rows` to the compiled QP, which holds ^comA_ρ and A_g."""
        force = self.external_force
        if force is None or qp.n_u == qp.n_act:
            return False
        qp.add_wrench_task(force, self.angular_momentum_gain, self.weights)  # checked there
        return True

    def _desired(self, robot: RobotModel, force: npt.ArrayLike) -> FloatArray:
        """Return [F_ext,des; τ_com,des] [N, N m] of (4.11), (4.10)."""
        return _core.com_wrench_target(
            as_array(force, "external_force", (3,)),
            robot.centroidal_matrix,
            robot.v,
            self.angular_momentum_gain,
        )
