"""Whole-body tasks in the form d_des = D u (thesis Sec. 4.2, (4.8)).

Each task carries its weights W (diagonal). The acceleration tasks all follow one pattern:
a task acceleration a = J q̈ + J̇v with q̈ = q̈_MB + Q u (4.7) gives

    D = J Q,    d_des = a_des − J̇v − J q̈_MB,

which is the foot task (4.21) with J the hybrid sole Jacobian, the torso task (4.24) with
its angular rows, and the posture task (4.27) with J = S_post, J̇v = 0.

Acceleration-task weights are given per unit of *input change* (the posture task's, with
``per_input_change`` false, per squared joint acceleration instead): row i gets w/‖D_i‖², so
that an acceleration error is measured by the smallest change of u that removes it. Light
links (G1's ankles and wrists) give rows ~10³ times larger than Talos's; unscaled, the
Hessian's condition number reaches 1e15 and an active-set solver stalls.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.wbc.dynamics import InputDynamics


class Task(NamedTuple):
    """d_des = D u with diagonal weights.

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


def _weights(weight: npt.ArrayLike, size: int) -> FloatArray:
    """Return the diagonal of W: a scalar is repeated, a vector must have ``size`` entries."""
    array = as_array(weight, "weight")
    if array.ndim == 0:
        return np.full(size, float(array))
    return as_array(array, "weight", (size,))


def acceleration_task(
    name: str,
    jacobian: FloatArray,
    drift: FloatArray,
    desired: npt.ArrayLike,
    dynamics: InputDynamics,
    weight: npt.ArrayLike,
    per_input_change: bool = True,
) -> Task:
    """Return the task a_des = J q̈ + J̇v as D u = d (4.21), (4.24), (4.27).

    ``weight`` is per unit of input change (see the module docstring), or, with
    ``per_input_change`` false, per squared unit of task acceleration.
    """
    a_des = as_array(desired, f"{name} desired acceleration", (jacobian.shape[0],))
    D = jacobian @ dynamics.Q
    d = a_des - drift - jacobian @ dynamics.multibody_acceleration
    weights = _weights(weight, jacobian.shape[0])
    if per_input_change:
        weights = weights / np.maximum(np.einsum("ij,ij->i", D, D), 1e-12)
    return Task(name, D, d, weights)


def com_wrench_task(
    com_wrench_map: FloatArray,
    external_force: npt.ArrayLike,
    com_torque: npt.ArrayLike,
    n_act: int,
    weight: npt.ArrayLike,
) -> Task:
    """Return the CoM wrench task (4.11): [F_ext,des; τ_com,des] = [0, ^comA_ρ] u."""
    D = np.hstack((np.zeros((6, n_act)), com_wrench_map))
    d = np.concatenate(
        (as_array(external_force, "external_force", (3,)), as_array(com_torque, "com_torque", (3,)))
    )
    return Task("com_wrench", D, d, _weights(weight, 6))


def regularization_task(size: int, weight: npt.ArrayLike) -> Task:
    """Return the input regularization (4.28): u_des = 0 = I u."""
    return Task("regularization", np.eye(size), np.zeros(size), _weights(weight, size))
