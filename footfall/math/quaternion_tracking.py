"""Quaternion regulation and tracking control (thesis Sec. 3.4.3).

The regulation law (3.31) drives ζ to a fixed ζ_ref,c along the sphere: a radial term keeps
ζ̈ consistent with ζᵀζ = 1, a proportional term unreels the arc length (3.24) onto the
tangent direction towards ζ_ref,c, and a damping term opposes ζ̇. Tracking applies the same
law to the relative quaternion ζ_rel = Z_ref,cᵀ ζ (3.35), whose reference is the identity,
and maps the result back through (3.37)–(3.38). The output is turned into an angular
acceleration by (3.42), ready for an orientation task of a whole-body controller. The laws
are computed in :mod:`footfall._core`, where the whole-body controller's frame tasks run
them too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import InvalidGainError
from footfall.math.pole_placement import pole_placement_gains
from footfall.math.quaternion import as_quaternion
from footfall.math.quaternion_spline import QuaternionPoint


@dataclass(frozen=True)
class QuaternionGains:
    """Gains of (3.31) and (3.34).

    Attributes
    ----------
    stiffness
        k_ζ,p [1/s²], positive.
    damping
        k_ζ,d [1/s], positive.
    """

    stiffness: float
    damping: float

    def __post_init__(self) -> None:
        if not (np.isfinite(self.stiffness) and self.stiffness > 0.0):
            raise InvalidGainError(f"stiffness must be positive, got {self.stiffness}")
        if not (np.isfinite(self.damping) and self.damping > 0.0):
            raise InvalidGainError(f"damping must be positive, got {self.damping}")

    @classmethod
    def from_poles(cls, first: float, second: float) -> QuaternionGains:
        """Return gains whose small-error tangent dynamics have the given poles [1/s].

        Pole placement of Sec. 3.2 for the second-order error system: k_ζ,p = λ₁λ₂,
        k_ζ,d = −(λ₁ + λ₂). Both poles must be negative.
        """
        if any(isinstance(p, complex) or not float(p) < 0.0 for p in (first, second)):
            raise InvalidGainError(f"poles must be negative and real, got {first}, {second}")
        k_1, k_2 = pole_placement_gains((first, second))
        return cls(stiffness=-float(k_1), damping=-float(k_2))


def closer_antipode(reference: QuaternionPoint, zeta: npt.ArrayLike) -> QuaternionPoint:
    """Return the reference or its antipode, whichever is closer to ζ (3.32)–(3.33).

    The acceleration flips with ζ and ζ̇, so the flipped trajectory is again consistent.
    """
    if float(reference.zeta @ as_quaternion(zeta, unit=False)) >= 0.0:
        return reference
    return QuaternionPoint(-reference.zeta, -reference.zeta_dot, -reference.zeta_ddot)


def regulation_acceleration(
    zeta: npt.ArrayLike,
    zeta_dot: npt.ArrayLike,
    zeta_ref_c: npt.ArrayLike,
    gains: QuaternionGains,
) -> FloatArray:
    r"""Return ζ̈_des of the regulation law (3.31) towards the fixed ζ_ref,c.

    .. math::
        \ddot ζ_{des} = −\dot ζ^T \dot ζ\, ζ
            + k_{ζ,p}\, l_{arc} \frac{(I − ζζ^T) ζ_{ref,c}}{\sin l_{arc}}
            − k_{ζ,d} \dot ζ, \qquad l_{arc} = \operatorname{acos}(ζ_{ref,c}^T ζ)

    This is (3.31) with λ → 0: for unit quaternions ‖(I − ζζᵀ) ζ_ref,c‖ = sin l_arc, so the
    thesis's normalisation √(ζ_ref,cᵀ(I − ζζᵀ)ζ_ref,c + λ²) is sin l_arc regularised by λ.
    The ratio l_arc / sin l_arc is evaluated in closed form (it tends to 1 at zero error), so
    no regularisation is needed; with λ > 0 the stiffness would fade to k_ζ,p l_arc/λ for
    errors below λ and leave a slowly decaying residual error. ζ_ref,c must be the antipode
    closer to ζ (3.32), which keeps l_arc ≤ π/2.
    """
    q = as_quaternion(zeta)
    qd = as_quaternion(zeta_dot, "zeta_dot", unit=False)
    q_ref = as_quaternion(zeta_ref_c, "zeta_ref_c")
    return _core.regulation_acceleration(q, qd, q_ref, gains.stiffness, gains.damping)


def tracking_acceleration(
    zeta: npt.ArrayLike,
    zeta_dot: npt.ArrayLike,
    reference: QuaternionPoint,
    gains: QuaternionGains,
) -> FloatArray:
    """Return ζ̈_des that tracks the trajectory ``reference`` (3.32)–(3.38).

    The relative quaternion ζ_rel = Z_ref,cᵀ ζ (3.35) and its rate (3.36) are regulated to
    [1, 0, 0, 0] by (3.34); (3.38) maps the result back: Z is linear in ζ, so Ż_ref,c =
    Z(ζ̇_ref,c) and Z̈_ref,c = Z(ζ̈_ref,c).
    """
    q = as_quaternion(zeta)
    qd = as_quaternion(zeta_dot, "zeta_dot", unit=False)
    z, z_dot, z_ddot = reference.checked()
    return _core.tracking_acceleration(q, qd, z, z_dot, z_ddot, gains.stiffness, gains.damping)


def angular_acceleration_command(
    zeta: npt.ArrayLike,
    omega: npt.ArrayLike,
    reference: QuaternionPoint,
    gains: QuaternionGains,
) -> FloatArray:
    """Return the world-frame ω̇_des [rad/s²] that tracks ``reference``.

    ζ̇ from ω by (3.41), ζ̈_des by :func:`tracking_acceleration`, ω̇_des by (3.42).

    Parameters
    ----------
    zeta
        Current orientation, unit quaternion.
    omega
        Current angular velocity in the world frame [rad/s], shape (3,).
    reference
        ζ_ref, ζ̇_ref, ζ̈_ref, e.g. from :class:`~footfall.math.QuaternionSpline`.
    gains
        Controller gains.
    """
    q = as_quaternion(zeta)
    w = as_array(omega, "omega", shape=(3,))
    z, z_dot, z_ddot = reference.checked()
    return _core.angular_acceleration_command(
        q, w, z, z_dot, z_ddot, gains.stiffness, gains.damping
    )
