"""The map from control inputs to accelerations (thesis (4.5)–(4.7)).

With u = [τ_act; ρ] (4.6), the equations of motion read M q̈ + h = τA_u u (4.5), with
τA_u = [S_act, Σ J_ciᵀ u_i]. Hence q̈ = q̈_MB + Q u with q̈_MB = −M⁻¹ h and Q = M⁻¹ τA_u
(4.7). Every acceleration task is linear in u through Q.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.linalg

from footfall._typing import FloatArray
from footfall.errors import RobotModelError
from footfall.robot.model import RobotModel
from footfall.wbc.contacts import ContactMaps


class InputDynamics(NamedTuple):
    """q̈ = q̈_MB + Q u.

    Attributes
    ----------
    torque_map
        τA_u, shape (nv, n_u).
    Q
        M⁻¹ τA_u, shape (nv, n_u).
    multibody_acceleration
        q̈_MB = −M⁻¹ h, shape (nv,).
    n_act
        Number of actuated joints (the first n_act entries of u).
    """

    torque_map: FloatArray
    Q: FloatArray
    multibody_acceleration: FloatArray
    n_act: int


def input_dynamics(robot: RobotModel, contacts: ContactMaps) -> InputDynamics:
    """Return (4.5)–(4.7) for the robot's current state and contacts."""
    nv = robot.nv
    n_act = nv - 6
    torque_map = np.zeros((nv, n_act + contacts.generalized.shape[1]))  # τA_u of (4.5):
    np.fill_diagonal(torque_map[6:, :n_act], 1.0)  # S_act, the joints' unit torques,
    torque_map[:, n_act:] = contacts.generalized  # and Σ J_ciᵀ u_i
    # M is finite and positive definite by construction (RobotModel.update checks q, v);
    # LAPACK's Cholesky directly, without scipy's per-call checks (a third of the time).
    factor, info = scipy.linalg.lapack.dpotrf(robot.mass_matrix, lower=False, clean=False)
    if info != 0:
        raise RobotModelError(f"the mass matrix is not positive definite (dpotrf info {info})")
    solved, _ = scipy.linalg.lapack.dpotrs(
        factor, np.column_stack((torque_map, robot.nonlinear_effects)), lower=False
    )
    return InputDynamics(torque_map, solved[:, :-1], -solved[:, -1], n_act)
