"""The task protocol and the row helpers (thesis Sec. 4.2, (4.8)).

A task gives, each tick, its rows in the form d_des = D u with diagonal weights W
(:class:`TaskRows`), from the robot's current state, the input dynamics (4.5)–(4.7) and
the contact maps (4.1)–(4.4) (:class:`TaskContext`), and its own reference; ``None`` when
it has nothing to ask this tick. The controller only stacks the rows, in the compiled QP of
the tick (:meth:`Task.add_rows`). A new task kind is one class with a ``rows`` method, in a
file of its own (:mod:`footfall.wbc.tasks`); the built-in kinds also override ``add_rows``
to hand the core their frame and desired acceleration instead of formed rows (a subclass
of one of them that changes ``rows`` must change ``add_rows`` too).

The acceleration tasks all follow one pattern: a task acceleration a = J q̈ + J̇v with
q̈ = q̈_MB + Q u (4.7) gives

    D = J Q,    d_des = a_des − J̇v − J q̈_MB,

which is the foot task (4.21) with J the hybrid sole Jacobian and the torso task (4.24) with
its angular rows. The posture task (4.27) has J = S_post, J̇v = 0: D is the joint rows of Q.
The regularization (4.28), u_des = 0 with D = I, is not a task here: it adds its weights to
the diagonal of H (:func:`footfall.wbc.qp.assemble`).

Acceleration-task weights are given per unit of *input change* (the posture task's, with
``per_input_change`` false, per squared joint acceleration instead): row i gets w/‖D_i‖², so
that an acceleration error is measured by the smallest change of u that removes it. Light
links (G1's ankles and wrists) give rows ~10³ times larger than Talos's; unscaled, the
Hessian's condition number reaches 1e15 and an active-set solver stalls.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import InvalidGainError, InvalidInputError, ShapeMismatchError
from footfall.robot.model import RobotModel
from footfall.wbc.dynamics import InputDynamics

if TYPE_CHECKING:  # contacts give their own rows: they import this module
    from footfall.wbc.contacts import ContactMaps


class TaskRows(NamedTuple):
    """d_des = D u with diagonal weights (4.8).

    Attributes
    ----------
    name
        For logs.
    D
        Task map, shape (m, n_u).
    d
        Desired task vector d_des, shape (m,).
    weights
        Diagonal of W_task, shape (m,).
    """

    name: str
    D: FloatArray
    d: FloatArray
    weights: FloatArray


class TaskContext:
    """What a task's rows are built from, one tick (after ``RobotModel.update``).

    Given either the dynamics and maps (a task tried alone), or the compiled QP of the tick,
    from which they are read on first use: a tick whose tasks are all built in never
    copies them out of the core.

    Attributes
    ----------
    robot
        The model, its state current.
    qp
        The tick's compiled QP (``footfall._core.WholeBodyQp``), or None.

    Raises
    ------
    InvalidInputError
        Neither the dynamics and maps nor a QP.
    """

    def __init__(
        self,
        robot: RobotModel,
        dynamics: InputDynamics | None = None,
        maps: ContactMaps | None = None,
        qp: _core.WholeBodyQp | None = None,
    ) -> None:
        if qp is None and (dynamics is None or maps is None):
            raise InvalidInputError("a task context needs the dynamics and maps, or the QP")
        self.robot = robot
        self.qp = qp
        self._dynamics = dynamics
        self._maps = maps

    @property
    def dynamics(self) -> InputDynamics:
        """q̈ = q̈_MB + Q u (4.5)–(4.7) for this tick's contacts."""
        if self._dynamics is None:
            assert self.qp is not None  # checked at construction
            Q, multibody_acceleration = self.qp.dynamics()
            self._dynamics = InputDynamics(Q, multibody_acceleration, self.qp.n_act)
        return self._dynamics

    @property
    def maps(self) -> ContactMaps:
        """The maps of the active contacts' force magnitudes ρ (4.1)–(4.4), (4.12)."""
        if self._maps is None:
            from footfall.wbc.contacts import ContactMaps  # here: it imports this module

            assert self.qp is not None
            self._maps = ContactMaps(*self.qp.maps())
        return self._maps


class Task(ABC):
    """A whole-body task: rows d_des = D u (4.8) from the model and its reference.

    Attributes
    ----------
    name
        For logs, and to find the task in a list.
    """

    name: str

    @abstractmethod
    def rows(self, context: TaskContext) -> TaskRows | None:
        """Return this tick's rows, or None when the task is inactive this tick."""

    def add_rows(self, context: TaskContext, qp: _core.WholeBodyQp) -> bool:
        """Add this tick's rows to the compiled QP; return False when inactive this tick.

        By default the rows of :meth:`rows`. The built-in tasks give the core what it needs
        to form them (a frame and its desired acceleration, say) instead: the same rows,
        without the task map passing through Python.
        """
        rows = self.rows(context)
        if rows is None:
            return False
        qp.add_rows(rows.D, rows.d, rows.weights)
        return True


def task_weights(weight: npt.ArrayLike, size: int) -> FloatArray:
    """Return the diagonal of W: a scalar is repeated, a vector must have ``size`` entries.

    Raises
    ------
    ShapeMismatchError, NonFiniteValueError, InvalidGainError
        A vector of another size, NaN, or a negative weight (W must be positive
        semi-definite for the QP (4.28) to be convex).
    """
    if isinstance(weight, float | int) and math.isfinite(weight) and weight >= 0.0:  # fast
        return np.full(size, float(weight))
    array = as_array(weight, "weight")
    if array.ndim == 0:
        array = np.full(size, float(array))
    if array.shape != (size,):
        raise ShapeMismatchError(f"weight must have shape ({size},), got {array.shape}")
    if (array < 0.0).any():
        raise InvalidGainError(f"task weights must be >= 0, got {array}")
    return array


def acceleration_rows(
    name: str,
    jacobian: FloatArray,
    drift: FloatArray,
    desired: npt.ArrayLike,
    dynamics: InputDynamics,
    weight: npt.ArrayLike,
    per_input_change: bool = True,
) -> TaskRows:
    """Return the rows of a_des = J q̈ + J̇v as D u = d (4.21), (4.24).

    ``weight`` is per unit of input change (see the module docstring), or, with
    ``per_input_change`` false, per squared unit of task acceleration.
    """
    rows = jacobian.shape[0]
    a_des = as_array(desired, f"{name} desired acceleration", (rows,))
    D, d, weights = _core.acceleration_rows(
        jacobian,
        drift,
        a_des,
        dynamics.Q,
        dynamics.multibody_acceleration,
        task_weights(weight, rows),
        per_input_change,
    )
    return TaskRows(name, D, d, weights)


def joint_acceleration_rows(
    name: str,
    desired: npt.ArrayLike,
    dynamics: InputDynamics,
    weight: npt.ArrayLike,
    per_input_change: bool = False,
) -> TaskRows:
    """Return the rows of q̈_act,des = S_post q̈ (4.27): D = Q's joint rows, d = q̈_des − q̈_MB,act.

    ``weight`` as in :func:`acceleration_rows`, by default per squared joint acceleration
    [1/(rad/s²)²].
    """
    n_act = dynamics.n_act
    a_des = as_array(desired, f"{name} desired acceleration", (n_act,))
    joints = slice(dynamics.Q.shape[0] - n_act, None)  # after the base's six
    D = dynamics.Q[joints]  # a view: no product to compile
    weights = task_weights(weight, n_act)
    if per_input_change:
        weights = _core.input_change_weights(D, weights)
    return TaskRows(name, D, a_des - dynamics.multibody_acceleration[joints], weights)
