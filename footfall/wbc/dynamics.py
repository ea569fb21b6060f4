"""The map from control inputs to accelerations (thesis (4.5)–(4.7)).

With u = [τ_act; ρ] (4.6), the equations of motion read M q̈ + h = τA_u u (4.5), with
τA_u = [S_act, Σ J_ciᵀ u_i]. Hence q̈ = q̈_MB + Q u with q̈_MB = −M⁻¹ h and Q = M⁻¹ τA_u
(4.7). Every acceleration task is linear in u through Q.

A known force F on the CoM beyond the contacts (the disturbance observer's estimate F̂ of
Sec. 5.3.4, which the reduced model takes to act at the CoM) enters as the generalized
force J_comᵀ F: the force spread over the bodies in proportion to their masses, since
J_com = Σ m_i J_i / m. Then q̈_MB = M⁻¹ (J_comᵀ F − h). For a robot uniformly heavier than
its model, F̂ = −Δm g and J_comᵀ F̂ is exactly the missing weight's torque at every joint.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

from footfall import _core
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
        q̈_MB = M⁻¹ (J_comᵀ F − h), shape (nv,); F = 0 unless a CoM force is given.
    n_act
        Number of actuated joints (the first n_act entries of u).
    """

    Q: FloatArray
    multibody_acceleration: FloatArray
    n_act: int


def input_dynamics(
    robot: RobotModel, contacts: ContactMaps, com_force: FloatArray | None = None
) -> InputDynamics:
    """Return (4.5)–(4.7) for the robot's current state and contacts.

    τA_u = [S_act, Σ J_ciᵀ u_i] with S_act the joints' unit torques, so the torque columns
    of Q are the joint columns of M⁻¹ and only the contact columns need a product.
    ``com_force`` [N], shape (3,), is a known force on the CoM besides the contacts (see
    the module docstring); None: none. Computed in :mod:`footfall._core`.
    """
    Q, multibody_acceleration = _core.input_dynamics(
        robot.inverse_mass_matrix,
        robot.nonlinear_effects,
        contacts.generalized,
        robot.com_jacobian,
        com_force,
    )
    return InputDynamics(Q, multibody_acceleration, robot.nv - 6)
