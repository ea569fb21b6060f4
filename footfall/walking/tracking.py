"""3D DCM tracking control (thesis Sec. 5.3.2) with the leaning law of Sec. 5.3.4.

The general VRP law (5.47) feeds back the CoM-to-DCM deviation and the DCM error,

    r_vrp,des = r_vrp,ref,1 + r₁ (x − ξ) + r₂ (ξ − ξ_ref,1),

with gains (5.50)–(5.51) from two closed-loop poles λ₁, λ₂ (5.49). The thesis's choice
λ₁ = −1/b, λ₂ = −k_ξ gives r₁ = 0, r₂ = 1 + b k_ξ: the DCM error decays as
Δξ̇ = −k_ξ Δξ (5.60) and the law becomes (5.61); as a force it is (5.62)–(5.63).

With an estimate F̂ of an unknown perturbation force the references are shifted by
−(b²/m) F̂ (5.78)–(5.79), so the robot leans into the force, and the force that the law
asks of the legs excludes what the perturbation already provides; for r₁ = 0 this is
(5.85)–(5.86).

Only the horizontal part of F̂ shifts the references (:func:`lean_offset`). Leaning is a
tilt of the body into a force; a vertical estimate, say the weight of a payload or of a
robot heavier than its model, would instead raise the DCM and CoM targets by
(b²/m) |F̂_z| (8.8 cm on Talos for 10 % more mass), stretching the legs until the robot
falls (measured: Talos at 3.6 s of ``walk-model-error``). The feed-forward −F̂ in
F_ext,des carries the vertical part in full, so the legs hold the extra weight at the
planned height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import InvalidGainError
from footfall.walking.dcm import gravity_force, time_constant
from footfall.walking.planner import DcmReference


def lean_offset(force_estimate: npt.ArrayLike | None, b: float, mass: float) -> FloatArray:
    """Return the reference shift −(b²/m) F̂ of leaning (5.78)–(5.79), horizontal only [m].

    None or zero: no shift. The vertical part of F̂ does not shift (see the module
    docstring).
    """
    if force_estimate is None:
        return np.zeros(3)
    return _lean_shift(as_array(force_estimate, "F_hat", (3,)), b, mass)


def _lean_shift(force_estimate: FloatArray, b: float, mass: float) -> FloatArray:
    """:func:`lean_offset` of a checked F̂ [N], by the compiled core."""
    return _core.lean_shift(force_estimate, b, mass)


@dataclass(frozen=True)
class DcmTrackingGains:
    """Gains r₁, r₂ of the VRP law (5.47) [-]."""

    r1: float
    r2: float

    @classmethod
    def from_dcm_gain(cls, k_xi: float, b: float) -> DcmTrackingGains:
        """Return r₁ = 0, r₂ = 1 + b k_ξ (5.61) for the DCM gain k_ξ [1/s] > 0."""
        if not (math.isfinite(k_xi) and k_xi > 0.0):
            raise InvalidGainError(f"k_xi must be positive, got {k_xi} 1/s")
        return cls(0.0, 1.0 + b * k_xi)

    @classmethod
    def from_poles(cls, first: float, second: float, b: float) -> DcmTrackingGains:
        """Return r₁, r₂ of (5.50)–(5.51) for the poles λ₁, λ₂ [1/s] of (5.48), both < 0."""
        if not (first < 0.0 and second < 0.0):
            raise InvalidGainError(f"poles must be negative, got {first}, {second}")
        return cls((1.0 + b * first) * (1.0 + b * second), 1.0 + b**2 * first * second)


@dataclass(frozen=True)
class DcmCommand:
    """Output of the DCM tracking law.

    Attributes
    ----------
    vrp
        r_vrp,des [m]: the total-force VRP, perturbation included.
    external_force
        F_ext,des [N]: what the contacts must apply.
    ecmp
        r_ecmp,des = x − (b²/m) F_ext,des [m].
    lean
        The shift of the references by leaning, :func:`lean_offset` of F̂ [m].
    """

    vrp: FloatArray
    external_force: FloatArray
    ecmp: FloatArray
    lean: FloatArray


class DcmTracker:
    """The DCM tracking law for a robot of mass ``mass`` [kg] and VRP height ``dz_vrp`` [m]."""

    def __init__(self, mass: float, dz_vrp: float, gains: DcmTrackingGains) -> None:
        if not (math.isfinite(mass) and mass > 0.0):
            raise InvalidGainError(f"mass must be positive, got {mass} kg")
        self.mass = float(mass)
        self.dz_vrp = float(dz_vrp)
        self.b = time_constant(dz_vrp)
        self.gains = gains
        self._law = _core.DcmLaw(self.mass, self.b, gains.r1, gains.r2, gravity_force(self.mass))

    @property
    def law(self) -> _core.DcmLaw:
        """The law's model and gains, for the compiled tick."""
        return self._law

    def command(
        self,
        position: npt.ArrayLike,
        velocity: npt.ArrayLike,
        reference: DcmReference,
        force_estimate: npt.ArrayLike | None = None,
    ) -> DcmCommand:
        """Return the desired VRP and external force for the CoM state and reference.

        Implements (5.47) / (5.52), and with ``force_estimate`` F̂ [N] the leaning law:
        references shifted by :func:`lean_offset`, and F_ext,des = (m/b²)(x − r_vrp,des)
        − F_g − F̂ (the total force less gravity and the estimated perturbation), which
        for r₁ = 0 is (5.86).
        """
        x = as_array(position, "CoM position", (3,))
        xd = as_array(velocity, "CoM velocity", (3,))
        F_hat = None if force_estimate is None else as_array(force_estimate, "F_hat", (3,))
        return self.track(x, x + self.b * xd, reference, F_hat)

    def track(
        self,
        position: FloatArray,
        dcm: FloatArray,
        reference: DcmReference,
        force_estimate: FloatArray | None,
    ) -> DcmCommand:
        """:meth:`command` for a checked x [m], ξ = x + b ẋ (5.20) [m] and F̂ [N].

        For a controller that checked its inputs once and has ξ at hand.
        """
        F_hat = _NO_FORCE if force_estimate is None else force_estimate
        vrp, external_force, ecmp, shift = _core.dcm_track(
            self._law, position, dcm, reference.vrp, reference.dcm, F_hat
        )
        return DcmCommand(vrp, external_force, ecmp, shift)


_NO_FORCE = np.zeros(3)
_NO_FORCE.flags.writeable = False
