"""The map from control inputs to accelerations (thesis (4.5)–(4.7)).

With u = [τ_act; ρ] (4.6), the equations of motion read M q̈ + h = τA_u u (4.5), with
τA_u = [S_act, Σ J_ciᵀ u_i]. Hence q̈ = q̈_MB + Q u with q̈_MB = −M⁻¹ h and Q = M⁻¹ τA_u
(4.7). Every acceleration task is linear in u through Q.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from footfall._typing import FloatArray
from footfall.robot.model import RobotModel

if TYPE_CHECKING:  # contacts import the tasks' base, which imports this module
    from footfall.wbc.contacts import ContactMaps


class InputDynamics(NamedTuple):
    """q̈ = q̈_MB + Q u.

    Attributes
    ----------
    Q
        M⁻¹ τA_u, shape (nv, n_u).
    multibody_acceleration
        q̈_MB = −M⁻¹ h, shape (nv,).
    n_act
        Number of actuated joints (the first n_act entries of u).
    """

    Q: FloatArray
    multibody_acceleration: FloatArray
    n_act: int


def input_dynamics(robot: RobotModel, contacts: ContactMaps) -> InputDynamics:
    """Return (4.5)–(4.7) for the robot's current state and contacts.

    τA_u = [S_act, Σ J_ciᵀ u_i] with S_act the joints' unit torques, so the torque columns
    of Q are the joint columns of M⁻¹ and only the contact columns need a product.
    """
    inverse = robot.inverse_mass_matrix
    n_act = robot.nv - 6
    Q = np.hstack((inverse[:, 6:], inverse @ contacts.generalized))
    return InputDynamics(Q, -inverse @ robot.nonlinear_effects, n_act)
