"""Unit quaternions and their maps to rotations and angular velocity (thesis Sec. 3.4).

Quaternions are scalar first, ζ = [η, ε] (3.14), and represent a rotation by (3.16)
(the Hamilton convention). Z(a) b is the quaternion product a ⊗ b, so ⁰ζ_b = ⁰Z_a ᵃζ_b
(3.19) composes like ⁰R_b = ⁰R_a ᵃR_b (3.20).

Frame of ω: the angular velocity of (3.39) and (3.41) is the *spatial* one, expressed in
the world frame: Ṙ = [ω×] R. This follows from ε̇ = ½(η ω + ω × ε) in (3.41) and is
checked by ``test_quaternion.py`` against a finite difference of R. The body-frame
velocity is Rᵀ ω.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError, NotRotationMatrixError, NotUnitQuaternionError

UNIT_NORM_TOLERANCE: float = _core.UNIT_NORM_TOLERANCE
"""Largest |‖ζ‖ − 1| accepted where (3.15) is required (1e-6; the core checks references
with the same bound)."""

IDENTITY: FloatArray = np.array([1.0, 0.0, 0.0, 0.0])
"""The identity rotation [1, 0, 0, 0]."""

_EYE3 = np.eye(3)


def as_quaternion(zeta: npt.ArrayLike, name: str = "zeta", *, unit: bool = True) -> FloatArray:
    """Return ``zeta`` as a shape-(4,) array; with ``unit``, check (3.15) ζᵀζ = 1.

    Raises
    ------
    ShapeMismatchError, NonFiniteValueError
        Not four finite numbers.
    NotUnitQuaternionError
        ``unit`` and |‖ζ‖ − 1| > :data:`UNIT_NORM_TOLERANCE`.
    """
    q = as_array(zeta, name, shape=(4,))
    if unit and abs(float(q @ q) - 1.0) > 2.0 * UNIT_NORM_TOLERANCE:
        raise NotUnitQuaternionError(
            f"{name} must be a unit quaternion (3.15), got norm {np.linalg.norm(q):.9f}"
        )
    return q


def skew(vector: npt.ArrayLike) -> FloatArray:
    """Return the skew-symmetric matrix [v×] of (2.8), such that [v×] w = v × w."""
    x, y, z = as_array(vector, "vector", shape=(3,))
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def from_axis_angle(axis: npt.ArrayLike, angle: float) -> FloatArray:
    """Return ζ = [cos(α/2), sin(α/2) u] (3.16) for a rotation by ``angle`` [rad] about u.

    Raises
    ------
    InvalidInputError
        ``axis`` has zero length.
    """
    u = as_array(axis, "axis", shape=(3,))
    norm = float(np.linalg.norm(u))
    if norm == 0.0:
        raise InvalidInputError("the rotation axis must not be zero")
    half = 0.5 * float(angle)
    return np.concatenate(([np.cos(half)], np.sin(half) * u / norm))


def from_rotation_vector(rotation_vector: npt.ArrayLike) -> FloatArray:
    """Return the quaternion of the rotation by ‖φ‖ [rad] about φ/‖φ‖ (exponential map).

    Exact for small angles too (no division by ‖φ‖ near zero).
    """
    phi = as_array(rotation_vector, "rotation_vector", shape=(3,))
    half = 0.5 * float(np.linalg.norm(phi))
    # sin(h)/h written with np.sinc, which is sin(πx)/(πx), so that h → 0 is exact.
    return np.concatenate(([np.cos(half)], 0.5 * np.sinc(half / np.pi) * phi))


def mapping_matrix(zeta: npt.ArrayLike) -> FloatArray:
    """Return the quaternion mapping matrix Z(ζ) of (3.17), with Z(a) b = a ⊗ b.

    ζ may be any 4-vector (Z is linear in ζ, so Ż = Z(ζ̇)); for a unit ζ, Z is orthogonal
    (3.18).
    """
    return _mapping_matrix(as_quaternion(zeta, unit=False))


def _mapping_matrix(q: FloatArray) -> FloatArray:
    """Z(ζ) of (3.17) for a checked shape-(4,) array."""
    eta, e1, e2, e3 = q.tolist()
    return np.array(
        [
            [eta, -e1, -e2, -e3],
            [e1, eta, -e3, e2],
            [e2, e3, eta, -e1],
            [e3, -e2, e1, eta],
        ]
    )


def multiply(zeta_a: npt.ArrayLike, zeta_b: npt.ArrayLike) -> FloatArray:
    """Return the product Z(ζ_a) ζ_b = ζ_a ⊗ ζ_b, the rotation R(ζ_a) R(ζ_b) (3.19)."""
    a = as_quaternion(zeta_a, "zeta_a", unit=False)
    b = as_quaternion(zeta_b, "zeta_b", unit=False)
    return _core.quaternion_product(a, b)


def relative(zeta_a: npt.ArrayLike, zeta_b: npt.ArrayLike) -> FloatArray:
    """Return ᵃζ_b = Z(⁰ζ_a)ᵀ ⁰ζ_b (3.19), the rotation of b seen from a."""
    a = as_quaternion(zeta_a, "zeta_a", unit=False)
    b = as_quaternion(zeta_b, "zeta_b", unit=False)
    return _core.quaternion_transposed_product(a, b)


def conjugate(zeta: npt.ArrayLike) -> FloatArray:
    """Return [η, −ε], the inverse rotation of a unit quaternion."""
    q = as_quaternion(zeta, unit=False)
    return np.concatenate(([q[0]], -q[1:]))


def to_rotation_matrix(zeta: npt.ArrayLike) -> FloatArray:
    """Return R(ζ) = 2(η² I + ε εᵀ + η [ε×]) − I (3.21); R(ζ) = R(−ζ)."""
    eta, x, y, z = as_quaternion(zeta).tolist()
    # (3.21) written out entry by entry.
    return np.array(
        [
            [2 * (eta * eta + x * x) - 1, 2 * (x * y - eta * z), 2 * (x * z + eta * y)],
            [2 * (x * y + eta * z), 2 * (eta * eta + y * y) - 1, 2 * (y * z - eta * x)],
            [2 * (x * z - eta * y), 2 * (y * z + eta * x), 2 * (eta * eta + z * z) - 1],
        ]
    )


def from_rotation_matrix(rotation: npt.ArrayLike, *, check: bool = True) -> FloatArray:
    """Return the unit quaternion with η ≥ 0 of a rotation matrix (inverse of (3.21)).

    Implements (3.22)–(3.23) where η is large. The thesis's (3.23) divides by η, which
    loses all precision as the angle nears 180° (η → 0); there the largest of |ε₁|, |ε₂|,
    |ε₃| is taken from the diagonal instead and the other components from the off-diagonal
    sums and differences (Shepperd's method), so every branch divides by a component of at
    least 1/2.

    ``check=False`` skips the orthonormality test, for matrices that are rotations by
    construction (a rigid-body library's frame placements, every control tick).

    Raises
    ------
    ShapeMismatchError, NonFiniteValueError
        Not a finite 3×3 array.
    NotRotationMatrixError
        ``check`` and the matrix is not orthonormal with determinant 1.
    """
    R = as_array(rotation, "rotation", shape=(3, 3))
    if check and (np.abs(R.T @ R - _EYE3).max() > UNIT_NORM_TOLERANCE or np.linalg.det(R) < 0.0):
        raise NotRotationMatrixError(f"rotation must be orthonormal with det 1, got\n{R}")
    return _core.quaternion_from_rotation(R)


def arc_length(zeta_i: npt.ArrayLike, zeta_j: npt.ArrayLike) -> float:
    """Return l_arc = acos(ζ_iᵀ ζ_j) (3.24) [rad] on the unit hypersphere.

    For ζ_iᵀζ_j ≥ 0 this is half the rotation angle between the two orientations. Evaluated
    as 2 atan2(‖ζ_i − ζ_j‖, ‖ζ_i + ζ_j‖), which equals (3.24) for unit quaternions and, unlike
    acos, keeps full precision for small arcs.
    """
    a = as_quaternion(zeta_i, "zeta_i")
    b = as_quaternion(zeta_j, "zeta_j")
    return 2.0 * float(np.arctan2(np.linalg.norm(a - b), np.linalg.norm(a + b)))


def rotation_angle(zeta_a: npt.ArrayLike, zeta_b: npt.ArrayLike) -> float:
    """Return the smallest angle [rad] in [0, π] that rotates orientation a into b.

    Twice the arc length (3.24) to the closer antipode of ζ_b.
    """
    a = as_quaternion(zeta_a, "zeta_a")
    b = as_quaternion(zeta_b, "zeta_b")
    return 2.0 * min(arc_length(a, b), arc_length(a, -b))


def e_matrix(zeta: npt.ArrayLike) -> FloatArray:
    """Return E(ζ) = −½ [εᵀ; [ε×] − η I] ∈ ℝ⁴ˣ³ (3.40); 4 EᵀE = I for a unit ζ.

    Also gives Ė of (3.43) when called with ζ̇, since E is linear in ζ.
    """
    return _e_matrix(as_quaternion(zeta, unit=False))


def _e_matrix(q: FloatArray) -> FloatArray:
    """E of (3.40) for a checked shape-(4,) array."""
    eta, x, y, z = (0.5 * q).tolist()
    return np.array([[-x, -y, -z], [eta, z, -y], [-z, eta, x], [y, -x, eta]])


def angular_velocity(zeta: npt.ArrayLike, zeta_dot: npt.ArrayLike) -> FloatArray:
    """Return ω = 4 Eᵀ ζ̇ (3.39) [rad/s], in the world frame."""
    q = as_quaternion(zeta, unit=False)
    return 4.0 * _e_matrix(q).T @ as_quaternion(zeta_dot, "zeta_dot", unit=False)


def quaternion_velocity(zeta: npt.ArrayLike, omega: npt.ArrayLike) -> FloatArray:
    """Return ζ̇ = E ω (3.41) [1/s] for a world-frame ω [rad/s]."""
    return _e_matrix(as_quaternion(zeta, unit=False)) @ as_array(omega, "omega", shape=(3,))


def angular_acceleration(
    zeta: npt.ArrayLike, zeta_dot: npt.ArrayLike, zeta_ddot: npt.ArrayLike
) -> FloatArray:
    """Return ω̇ = 4 (Eᵀ ζ̈ + Ėᵀ ζ̇) (3.42) [rad/s²], in the world frame.

    Only the part of ζ̈ tangent to the unit sphere matters: 4Eᵀ ignores the radial part.
    """
    q = as_quaternion(zeta, unit=False)
    zd = as_quaternion(zeta_dot, "zeta_dot", unit=False)
    zdd = as_quaternion(zeta_ddot, "zeta_ddot", unit=False)
    return _core.angular_acceleration(q, zd, zdd)


def quaternion_acceleration(
    zeta: npt.ArrayLike, omega: npt.ArrayLike, omega_dot: npt.ArrayLike
) -> FloatArray:
    """Return ζ̈ = Ė ω + E ω̇ (3.44) [1/s²], with Ė of (3.43) built from ζ̇ = E ω."""
    w = as_array(omega, "omega", shape=(3,))
    E = _e_matrix(as_quaternion(zeta, unit=False))
    E_dot = _e_matrix(E @ w)  # (3.43)
    return E_dot @ w + E @ as_array(omega_dot, "omega_dot", shape=(3,))
