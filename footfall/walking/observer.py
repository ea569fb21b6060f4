"""Momentum-based disturbance observer (thesis Sec. 5.3.4, after De Luca).

The estimate F̂ of an unknown force follows the true one as a first-order lag with rate
k_F (5.70). Discretely (5.75)–(5.76):

    F̂_k = k_F (m ẋ_k − p̂_k),    p̂_{k+1} = p̂_k + (F_known,k + F̂_k) Δt,

with F_known = F_ext + F_g the known forces applied during the step.

The thesis advises limiting F̂ "to avoid over-compensation". A clipped estimate alone would
let m ẋ − p̂ wind up while a large force lasts and the estimate lag long after it ends;
here p̂ is reset to m ẋ − F̂/k_F whenever the limit acts (back-calculation anti-windup).
"""

from __future__ import annotations

import math

import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array, as_positive_duration
from footfall._typing import FloatArray
from footfall.errors import InvalidGainError


class DisturbanceObserver:
    """Estimate of the unknown force on the CoM.

    Parameters
    ----------
    mass
        m [kg].
    gain
        k_F [1/s] > 0.
    initial_velocity
        ẋ(0) [m/s]: p̂₀ = m ẋ(0).
    force_limit
        Largest |F̂| [N]; ``inf`` for none.
    """

    def __init__(
        self,
        mass: float,
        gain: float,
        initial_velocity: npt.ArrayLike,
        force_limit: float = math.inf,
    ) -> None:
        if not (math.isfinite(gain) and gain > 0.0):
            raise InvalidGainError(f"observer gain k_F must be positive, got {gain} 1/s")
        if not force_limit > 0.0:
            raise InvalidGainError(f"force_limit must be positive, got {force_limit} N")
        self.mass = float(mass)
        self.gain = float(gain)
        self.force_limit = float(force_limit)
        velocity = as_array(initial_velocity, "initial_velocity", (3,))
        self.core = _core.DisturbanceObserver(self.mass, self.gain, velocity, self.force_limit)
        """The compiled observer, which a compiled tick takes a copy of."""

    @property
    def estimate(self) -> FloatArray:
        """The latest F̂ [N]."""
        return self.core.estimate

    def update(self, velocity: npt.ArrayLike) -> FloatArray:
        """Return F̂_k (5.75) for the measured CoM velocity ẋ_k [m/s], limited in norm."""
        return self.core.estimate_from(as_array(velocity, "velocity", (3,)))

    def integrate(self, known_force: npt.ArrayLike, dt: float) -> None:
        """Advance p̂ by (5.76) with F_known = F_ext + F_g [N] applied over ``dt`` [s]."""
        known = as_array(known_force, "known_force", (3,))
        self.core.advance(known, as_positive_duration(dt, "dt"))
