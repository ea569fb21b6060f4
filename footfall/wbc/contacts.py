"""Contacts as linear force generators (thesis Sec. 4.1).

Each sole in contact has four corner points and each corner four unit forces u_i along the
edges of a friction pyramid inside the friction cone of coefficient μ (Fig. 4.1). A contact
force is f_i = u_i ρ_i with ρ_i ≥ 0 (4.1). This module returns, for the stacked ρ of all
contacts, the generalized-force map Σ J_ciᵀ u_i of (4.5) and the CoM-wrench map of
(4.11)–(4.12), whose columns are [u_i; (x_ci − x_com) × u_i] (4.4) taken about the CoM.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import InvalidGainError
from footfall.robot.model import RobotModel

EDGES_PER_CORNER = 4


@dataclass(frozen=True)
class SoleContact:
    """A flat sole contact.

    Attributes
    ----------
    frame
        The sole frame (origin at the sole centre, z along the contact normal).
    corners
        Corner positions in the sole frame [m], shape (4, 3).
    friction
        μ, the friction coefficient.
    """

    frame: str
    corners: FloatArray
    friction: float = 0.7

    def __post_init__(self) -> None:
        if not (math.isfinite(self.friction) and self.friction > 0.0):
            raise InvalidGainError(f"friction must be positive, got {self.friction}")
        object.__setattr__(
            self, "corners", np.asarray(self.corners, dtype=np.float64).reshape(-1, 3)
        )

    @property
    def size(self) -> int:
        """Number of force magnitudes ρ of this contact."""
        return EDGES_PER_CORNER * len(self.corners)


def pyramid_edges(normal: FloatArray, tangent: FloatArray, friction: float) -> FloatArray:
    """Return the 4 unit edge directions of the friction pyramid, shape (4, 3).

    The pyramid's edges are normal ± μ t₁ and normal ± μ t₂ (normalised); it lies inside
    the cone of coefficient μ, touching it along the tangent directions.
    """
    bitangent = np.cross(normal, tangent)
    edges = np.array(
        [
            normal + friction * tangent,
            normal - friction * tangent,
            normal + friction * bitangent,
            normal - friction * bitangent,
        ]
    )
    return edges / np.linalg.norm(edges, axis=1, keepdims=True)


class ContactMaps(NamedTuple):
    """Maps from the stacked force magnitudes ρ (n_ρ).

    Attributes
    ----------
    generalized
        Σ J_ciᵀ u_i, shape (nv, n_ρ): generalized forces of (4.5).
    com_wrench
        ^comA_ρ, shape (6, n_ρ): [force; moment about the CoM] (4.12).
    directions, points
        u_i and the contact points x_ci in the world [m], each shape (n_ρ, 3).
    """

    generalized: FloatArray
    com_wrench: FloatArray
    directions: FloatArray
    points: FloatArray


def contact_maps(robot: RobotModel, contacts: tuple[SoleContact, ...]) -> ContactMaps:
    """Return the maps of ρ for the robot's current state (after ``robot.update``).

    Order of ρ: contact by contact, corner by corner, edge by edge.
    """
    generalized, wrench, directions, points = [], [], [], []
    for contact in contacts:
        placement = robot.frame_placement(contact.frame)
        R, origin = placement.rotation, placement.translation
        J = robot.frame_jacobian(contact.frame)  # hybrid: velocity of the sole origin
        edges = pyramid_edges(R[:, 2], R[:, 0], contact.friction)  # (4, 3)
        offsets = contact.corners @ R.T  # corner positions relative to the origin, world axes
        # Corner point Jacobians transposed, (corners, nv, 3): J_lin − [offset×] J_ang.
        J_points = J[:3].T[None] - np.cross(offsets[:, None, :], J[3:].T[None])
        generalized.append(np.einsum("knc,ec->nke", J_points, edges).reshape(robot.nv, -1))
        u = np.tile(edges, (len(offsets), 1))  # (corners · edges, 3)
        x = np.repeat(origin + offsets, len(edges), axis=0)
        wrench.append(np.vstack((u.T, np.cross(x - robot.com, u).T)))  # (4.4) about the CoM
        directions.append(u)
        points.append(x)
    if not contacts:
        return ContactMaps(
            np.zeros((robot.nv, 0)), np.zeros((6, 0)), np.zeros((0, 3)), np.zeros((0, 3))
        )
    return ContactMaps(
        np.hstack(generalized), np.hstack(wrench), np.vstack(directions), np.vstack(points)
    )
