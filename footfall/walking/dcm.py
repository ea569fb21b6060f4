"""Divergent Component of Motion, eCMP and VRP: the point relations of Sec. 5.2.

With the time constant b = √(Δz_vrp/g) (5.29):

- DCM ξ = x + b ẋ (5.20), and the CoM follows it: ẋ = −(x − ξ)/b (5.21);
- eCMP: F_ext = (m/b²)(x − r_ecmp) (5.27);
- VRP: r_vrp = r_ecmp + [0, 0, Δz_vrp] (5.28), F_com = (m/b²)(x − r_vrp) (5.32), and
  ξ̇ = (ξ − r_vrp)/b (5.30).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY, GRAVITY_VECTOR
from footfall.errors import InvalidInputError


def time_constant(dz_vrp: float) -> float:
    """Return b = √(Δz_vrp/g) [s] (5.29) for the VRP height Δz_vrp [m] above the eCMP.

    Raises
    ------
    InvalidInputError
        Δz_vrp is not positive and finite.
    """
    if not (math.isfinite(dz_vrp) and dz_vrp > 0.0):
        raise InvalidInputError(f"dz_vrp must be positive, got {dz_vrp} m")
    return math.sqrt(dz_vrp / GRAVITY)


def dcm(position: npt.ArrayLike, velocity: npt.ArrayLike, b: float) -> FloatArray:
    """Return ξ = x + b ẋ [m] (5.20)."""
    return np.asarray(position, dtype=float) + b * np.asarray(velocity, dtype=float)


def com_velocity(position: npt.ArrayLike, dcm_position: npt.ArrayLike, b: float) -> FloatArray:
    """Return ẋ = −(x − ξ)/b [m/s] (5.21)."""
    return -(np.asarray(position, dtype=float) - np.asarray(dcm_position, dtype=float)) / b


def vrp_from_ecmp(ecmp: npt.ArrayLike, dz_vrp: float) -> FloatArray:
    """Return r_vrp = r_ecmp + [0, 0, Δz_vrp] [m] (5.28)."""
    return np.asarray(ecmp, dtype=float) + np.array([0.0, 0.0, dz_vrp])


def ecmp_from_vrp(vrp: npt.ArrayLike, dz_vrp: float) -> FloatArray:
    """Return r_ecmp = r_vrp − [0, 0, Δz_vrp] [m], the inverse of (5.28)."""
    return np.asarray(vrp, dtype=float) - np.array([0.0, 0.0, dz_vrp])


def external_force_from_ecmp(
    position: npt.ArrayLike, ecmp: npt.ArrayLike, mass: float, b: float
) -> FloatArray:
    """Return F_ext = (m/b²)(x − r_ecmp) [N] (5.27)."""
    return mass / b**2 * (np.asarray(position, dtype=float) - np.asarray(ecmp, dtype=float))


def ecmp_from_external_force(
    position: npt.ArrayLike, external_force: npt.ArrayLike, mass: float, b: float
) -> FloatArray:
    """Return r_ecmp = x − (b²/m) F_ext [m], the inverse of (5.27)."""
    return np.asarray(position, dtype=float) - b**2 / mass * np.asarray(external_force, dtype=float)


def com_force_from_vrp(
    position: npt.ArrayLike, vrp: npt.ArrayLike, mass: float, b: float
) -> FloatArray:
    """Return F_com = (m/b²)(x − r_vrp) [N] (5.32), gravity included."""
    return mass / b**2 * (np.asarray(position, dtype=float) - np.asarray(vrp, dtype=float))


def external_force_from_vrp(
    position: npt.ArrayLike, vrp_des: npt.ArrayLike, mass: float, dz_vrp: float
) -> FloatArray:
    """Return F_ext,des = (m/b²)(x − (r_vrp,des − [0, 0, Δz_vrp])) [N] (5.33).

    Equal to F_com,des − F_g.
    """
    b = time_constant(dz_vrp)
    return external_force_from_ecmp(position, ecmp_from_vrp(vrp_des, dz_vrp), mass, b)


def gravity_force(mass: float) -> FloatArray:
    """Return F_g = m [0, 0, −g] [N]."""
    return mass * GRAVITY_VECTOR
