"""Contacts as linear force generators (thesis Sec. 4.1).

Each sole in contact has four corner points and each corner four unit forces u_i along the
edges of a friction pyramid inside the friction cone of coefficient μ (Fig. 4.1). A contact
force is f_i = u_i ρ_i with ρ_i ≥ 0 (4.1). This module returns, for the stacked ρ of all
contacts, the generalized-force map Σ J_ciᵀ u_i of (4.5) and the CoM-wrench map of
(4.11)–(4.12), whose columns are [u_i; (x_ci − x_com) × u_i] (4.4) taken about the CoM.

In the sole frame the edges and corners are constant, so each contact keeps its wrench
basis B (6 × n_ρ): columns [u_i; c_i × u_i] about the sole origin. With the sole's
rotation R, origin p and hybrid Jacobian J (linear rows first), the world basis is
B_w = diag(R, R) B, the generalized forces are Jᵀ B_w (a force u at p + R c does the
virtual work of the wrench [u; R c × u] at p), and the CoM wrench is B_w shifted from p to
the CoM: moment rows plus (p − x_com) × u.

A sole in contact also holds still: its rows ask for zero sole acceleration (4.21) at a
high weight (footnote 4 of chapter 4), so a contact is a task too (:meth:`SoleContact.rows`),
active while the contact is. The controller's compiled QP forms the same rows and maps from
each contact's frame, basis and weight (:mod:`footfall._core`); the functions here give
them to look at and to test.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from footfall import _core
from footfall._typing import FloatArray
from footfall.errors import InvalidGainError
from footfall.robot.model import RobotModel
from footfall.wbc.tasks.base import TaskContext, TaskRows, acceleration_rows

EDGES_PER_CORNER = 4

_REST = np.zeros(6)
_REST.flags.writeable = False  # a sole at rest: zero acceleration, shared by every tick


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
    weight
        Of its zero-acceleration rows, per unit of input change
        (:mod:`footfall.wbc.tasks.base`).
    basis
        The wrench basis B about the sole origin in the sole frame, shape (6, n_ρ):
        column i is [u_i; c_i × u_i], corner by corner, edge by edge (derived).
    """

    frame: str
    corners: FloatArray
    friction: float = 0.7
    weight: float = 1e5
    basis: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.friction) and self.friction > 0.0):
            raise InvalidGainError(f"friction must be positive, got {self.friction}")
        if not (math.isfinite(self.weight) and self.weight > 0.0):
            raise InvalidGainError(f"contact weight must be positive, got {self.weight}")
        corners = np.asarray(self.corners, dtype=np.float64).reshape(-1, 3)
        edges = pyramid_edges(np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]), self.friction)
        u = np.tile(edges, (len(corners), 1))
        c = np.repeat(corners, EDGES_PER_CORNER, axis=0)
        object.__setattr__(self, "corners", corners)
        object.__setattr__(self, "basis", np.vstack((u.T, np.cross(c, u).T)))

    @property
    def name(self) -> str:
        """The contact's name: its frame's."""
        return self.frame

    @property
    def size(self) -> int:
        """Number of force magnitudes ρ of this contact."""
        return EDGES_PER_CORNER * len(self.corners)

    def rows(self, context: TaskContext) -> TaskRows:
        """Return the stance rows: zero hybrid acceleration of the sole frame (4.21)."""
        robot = context.robot
        J, drift = robot.frame_jacobian(self.frame), robot.frame_drift(self.frame)
        return acceleration_rows(self.frame, J, drift, _REST, context.dynamics, self.weight)


class ContactMaps(NamedTuple):
    """Maps from the stacked force magnitudes ρ (n_ρ).

    Attributes
    ----------
    generalized
        Σ J_ciᵀ u_i, shape (nv, n_ρ): generalized forces of (4.5).
    com_wrench
        ^comA_ρ, shape (6, n_ρ): [force; moment about the CoM] (4.12).
    sole_wrenches
        Per contact, its world wrench basis B_w, shape (6, contact.size): the contact's
        [force; moment about the sole origin] in world axes is B_w ρ_contact; its first
        three rows are the unit forces u_i.
    """

    generalized: FloatArray
    com_wrench: FloatArray
    sole_wrenches: tuple[FloatArray, ...]


def contact_maps(robot: RobotModel, contacts: tuple[SoleContact, ...]) -> ContactMaps:
    """Return the maps of ρ for the robot's current state (after ``robot.update``).

    Order of ρ: contact by contact, corner by corner, edge by edge. Computed in
    :mod:`footfall._core` (the module docstring gives the formulas).
    """
    placements = [robot.frame_placement(contact.frame) for contact in contacts]
    generalized, com_wrench, sole_wrenches = _core.contact_maps(
        [placement.rotation for placement in placements],
        [placement.translation for placement in placements],
        [robot.frame_jacobian(contact.frame) for contact in contacts],
        [contact.basis for contact in contacts],
        robot.com,
        robot.nv,
    )
    return ContactMaps(generalized, com_wrench, sole_wrenches)
