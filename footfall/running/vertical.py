"""Vertical stance plan (thesis Sec. 6.4.1).

During stance i the CoM height is a quartic z(t) = t_z(t)ᵀ p_z,i, t ∈ [0, T_s,i]. Four linear
conditions (6.9) fix the touch-down state and zero leg force (z̈ = −g) at both ends; their
solutions form a line p_z,0 + r_z p̃_z (6.10)–(6.11), explicitly (6.22)

    p_z = [z_TD, ż_TD, −g/2, −2 T_s p̃_z, p̃_z].

The fifth condition is the apex of the following flight, z_TO + ż_TO²/(2g) = z_apex,des
(6.12)–(6.16), whose valid root is (6.17); the last previewed stance instead ends at rest
vertically, ż_TO,N = 0. The compiled core computes (6.17) and (6.22), for the planner's
previews (:func:`~footfall.running.targeting.vertical_preview`) and here alike.
"""

from __future__ import annotations

from dataclasses import dataclass

from footfall import _core
from footfall._checks import as_positive_duration
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY
from footfall.math import time_vector


def apex_null_space_parameter(
    touchdown_height: float, touchdown_velocity: float, stance_time: float, apex: float
) -> float:
    """Return p̃_z of (6.17) for the apex height ``apex`` [m] after the stance.

    p̃_z = (2ż_TD − g T_s − Γ)/(4T_s³) with Γ = √(g (g T_s² − 4ż_TD T_s + 8(z_apex − z_TD))),
    computed by the compiled core (the preview plans every stance with it).

    Raises
    ------
    InfeasibleGaitError
        The radicand of Γ is negative: no stance of this duration reaches the apex.
    """
    T = as_positive_duration(stance_time, "stance time T_s")
    return _core.apex_null_space_parameter(
        float(touchdown_height), float(touchdown_velocity), T, float(apex), GRAVITY
    )


def rest_null_space_parameter(touchdown_velocity: float, stance_time: float) -> float:
    """Return p̃_z giving ż_TO = 0: ż_TD − g T − 2 p̃_z T³ = 0 (terminal constraint)."""
    T = as_positive_duration(stance_time, "stance time T_s")
    return _core.rest_null_space_parameter(float(touchdown_velocity), T, GRAVITY)


@dataclass(frozen=True)
class VerticalPlan:
    """One stance's vertical polynomial.

    Attributes
    ----------
    coefficients
        p_z (6.22), ascending powers of t [s], shape (5,).
    stance_time
        T_s [s].
    null_parameter
        p̃_z [m/s⁴].
    """

    coefficients: FloatArray
    stance_time: float
    null_parameter: float

    @classmethod
    def through(
        cls,
        touchdown_height: float,
        touchdown_velocity: float,
        stance_time: float,
        apex: float | None,
    ) -> VerticalPlan:
        """Return the plan to the apex ``apex`` [m], or to rest (ż_TO = 0) for None.

        Raises
        ------
        InfeasibleGaitError
            No real root (6.17), or the root takes off downwards: the apex would lie
            behind the take-off, and the next flight would not rise.
        """
        T = as_positive_duration(stance_time, "stance time T_s")
        coefficients, p = _core.vertical_plan_through(
            float(touchdown_height), float(touchdown_velocity), T, apex, GRAVITY
        )  # (6.17) or rest, (6.22)
        return cls(coefficients, T, p)

    def evaluate(self, t: float, derivative: int = 0) -> float:
        """Return z⁽ᵈ⁾(t) [m/sᵈ] (6.2)."""
        return float(time_vector(t, 4, derivative) @ self.coefficients)

    def takeoff(self) -> tuple[float, float]:
        """Return z_TO [m] and ż_TO [m/s] (6.12)–(6.13)."""
        return self.evaluate(self.stance_time), self.evaluate(self.stance_time, 1)
