"""Asymptotic constraint attractors, ACA (thesis Sec. 3.3).

An ACA is a reference dynamics that, followed exactly, converges to a limit without
crossing it. Bounding the commanded acceleration by the attractors of all position and
velocity limits keeps a double integrator inside its limits while leaving the desired
acceleration untouched far from them:

- position limit (3.9): q̈ = −λ₁λ₂ (q − q_lim) + (λ₁ + λ₂) q̇,
- velocity limit (3.10): q̈ = λ_v (q̇ − q̇_lim),
- bounds (3.11)–(3.12) and the feasible acceleration (3.13).

The bounds are computed in :mod:`footfall._core`, where the whole-body QP bounds its joint
accelerations with them.

Why it is safe: with s = q̇ − λ₁(q − q_max), an acceleration at or below the upper
position ACA gives ṡ ≤ λ₂ s, so s ≤ 0 is invariant, and s ≤ 0 with q ≤ q_max keeps
q ≤ q_max. Every state at rest inside the limits has s ≤ 0.

When the state has left the attractors' capture region, the lower bound of (3.11) can
exceed the upper bound of (3.12), and (3.13) would silently favour the lower one. Here the
velocity bounds are instead clipped into the interval of the two position bounds,

    q̈_lower = clip(q̈_vel,lower, q̈_pos,lower, q̈_pos,upper),
    q̈_upper = clip(q̈_vel,upper, q̈_pos,lower, q̈_pos,upper),

which equals (3.11)–(3.12) whenever those are consistent, always gives q̈_lower ≤ q̈_upper
(the two position ACAs never cross for q_min < q_max), and gives position limits, the hard
end stops, priority over velocity limits. Such bounds can go straight into a QP.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import InvalidGainError, InvalidInputError, ShapeMismatchError
from footfall.math.pole_placement import pole_placement_gains


@dataclass(frozen=True)
class AttractorPoles:
    """Eigenvalues of the attractors; negative and real, so that they do not overshoot.

    Faster poles widen the region where the desired acceleration is untouched but need
    larger accelerations once an attractor is active.

    Attributes
    ----------
    position
        λ_pos,1, λ_pos,2 of (3.9) [1/s].
    velocity
        λ_vel of (3.10) [1/s].
    """

    position: tuple[float, float] = (-20.0, -20.0)
    velocity: float = -50.0

    def __post_init__(self) -> None:
        poles = (*self.position, self.velocity)
        if not all(np.isfinite(p) and p < 0.0 for p in poles):
            raise InvalidGainError(f"attractor poles must be negative and real, got {poles}")

    @cached_property
    def position_gains(self) -> tuple[float, float]:
        """k_p = −λ₁λ₂ [1/s²] and k_d = λ₁ + λ₂ [1/s] of (3.9), by pole placement (Sec. 3.2)."""
        k_p, k_d = pole_placement_gains(self.position)
        return float(k_p), float(k_d)

    @cached_property
    def gains(self) -> FloatArray:
        """[k_p, k_d, λ_vel]: the gains of (3.9)–(3.10) as :mod:`footfall._core` takes them."""
        return np.array([*self.position_gains, self.velocity])


@dataclass(frozen=True)
class MotionLimits:
    """Position and velocity limits of n coordinates (joints or Cartesian); ±inf for none.

    Attributes
    ----------
    position_lower, position_upper
        q_min, q_max, shape (n,) [rad] or [m].
    velocity_lower, velocity_upper
        q̇_min, q̇_max, shape (n,) [rad/s] or [m/s].
    """

    position_lower: FloatArray
    position_upper: FloatArray
    velocity_lower: FloatArray
    velocity_upper: FloatArray

    @classmethod
    def symmetric_velocity(
        cls,
        position_lower: npt.ArrayLike,
        position_upper: npt.ArrayLike,
        velocity_max: npt.ArrayLike,
    ) -> MotionLimits:
        """Return limits with the velocity bound ±``velocity_max``, as URDFs state them.

        A scalar ``velocity_max`` applies to every coordinate.
        """
        lower = as_array(position_lower, "position_lower", allow_infinite=True)
        velocity = np.abs(as_array(velocity_max, "velocity_max", allow_infinite=True))
        if velocity.ndim == 0:
            velocity = np.full(lower.shape, float(velocity))
        return cls(
            lower,
            as_array(position_upper, "position_upper", allow_infinite=True),
            -velocity,
            velocity,
        )

    def __post_init__(self) -> None:
        arrays = {
            name: as_array(getattr(self, name), name, shape=(None,), allow_infinite=True)
            for name in ("position_lower", "position_upper", "velocity_lower", "velocity_upper")
        }
        sizes = {a.size for a in arrays.values()}
        if len(sizes) != 1:
            raise ShapeMismatchError(
                f"all limits need the same length, got { {k: v.size for k, v in arrays.items()} }"
            )
        for name, array in arrays.items():
            object.__setattr__(self, name, array)
        if np.any(arrays["position_lower"] >= arrays["position_upper"]):
            raise InvalidInputError("every position lower limit must be below its upper limit")
        if np.any(arrays["velocity_lower"] >= arrays["velocity_upper"]):
            raise InvalidInputError("every velocity lower limit must be below its upper limit")

    @property
    def size(self) -> int:
        """Number of limited coordinates n."""
        return int(self.position_lower.size)

    @cached_property
    def rows(self) -> FloatArray:
        """[q_min; q_max; q̇_min; q̇_max], shape (4, n), as :mod:`footfall._core` takes them."""
        return np.vstack(
            (self.position_lower, self.position_upper, self.velocity_lower, self.velocity_upper)
        )


_DEFAULT_POLES = AttractorPoles()


class AccelerationBounds(NamedTuple):
    """Feasible acceleration interval [lower, upper], each shape (n,) [rad/s²] or [m/s²]."""

    lower: FloatArray
    upper: FloatArray


def acceleration_bounds(
    position: npt.ArrayLike,
    velocity: npt.ArrayLike,
    limits: MotionLimits,
    poles: AttractorPoles | None = None,
) -> AccelerationBounds:
    """Return the acceleration interval allowed by the attractors of all limits.

    Implements (3.9)–(3.12), with the crossing rule of the module docstring.

    Parameters
    ----------
    position, velocity
        Current q, q̇, shape (n,).
    limits
        The limits of the n coordinates.
    poles
        Attractor eigenvalues; default :class:`AttractorPoles`.
    """
    poles = poles or _DEFAULT_POLES
    n = limits.size
    q = as_array(position, "position", shape=(n,))
    qd = as_array(velocity, "velocity", shape=(n,))
    return AccelerationBounds(*_core.acceleration_bounds(q, qd, limits.rows, poles.gains))


def feasible_acceleration(
    desired_acceleration: npt.ArrayLike, bounds: AccelerationBounds
) -> FloatArray:
    """Return q̈_feas = max(q̈_lower, min(q̈_upper, q̈_des)) (3.13).

    Parameters
    ----------
    desired_acceleration
        q̈_des, shape (n,), e.g. from a PID law (3.8).
    bounds
        From :func:`acceleration_bounds`.
    """
    qdd = as_array(desired_acceleration, "desired_acceleration", shape=bounds.lower.shape)
    result: FloatArray = np.maximum(bounds.lower, np.minimum(bounds.upper, qdd))
    return result
