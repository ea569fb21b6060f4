"""Horizontal stance plan with force focusing (thesis Sec. 6.4.2).

Per horizontal axis χ ∈ {x, y}, the CoM during stance i is a quintic χ(t) = t_χ(t)ᵀ p_χ,i.
Five linear conditions (6.18) fix the touch-down state, zero horizontal force at both ends
and the next touch-down position after the flight of duration T_f (6.19); the one free
direction r_χ of their solutions (6.20) shapes the leg-force rays. The rays meet the floor
at χ_int(t) = d_χ(t)ᵀ p_χ (6.21), (6.26), whose mean over the stance is e_χᵀ p_χ (6.27)–
(6.28) and mean-square spread pᵀ M p (6.29)–(6.34). The focusing choice p̃* (6.35) gives
the map Ω B⁺ (6.36) from conditions to parameters; setting the mean intersection to the
foot gives the touch-down-state and foot maps of (6.37)–(6.38), and (6.39) previews the
next touch-down.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY
from footfall.math import time_vector
from footfall.running.vertical import VerticalPlan

ORDER = 5
"""Horizontal polynomial order: six parameters."""


_TOUCHDOWN_ROWS = np.array([time_vector(0.0, ORDER, d) for d in range(3)])
"""t_χ(0), t_χ̇(0), t_χ̈(0): the touch-down rows of B_χ (6.18), the same for every stance."""


def _takeoff_rows(stance_time: float, flight_time: float) -> tuple[FloatArray, FloatArray]:
    """Return B_χ of (6.18), shape (5, 6), and S of (6.39), shape (2, 6).

    They share the take-off rows t_χ̇(T_s) and t_χ(T_s) + T_f t_χ̇(T_s) (6.19).
    """
    T = stance_time
    velocity = time_vector(T, ORDER, 1)
    landing = time_vector(T, ORDER, 0) + flight_time * velocity  # (6.19)
    B = np.empty((5, ORDER + 1))
    B[:3] = _TOUCHDOWN_ROWS
    B[3] = time_vector(T, ORDER, 2)
    B[4] = landing
    S = np.empty((2, ORDER + 1))
    S[0] = landing
    S[1] = velocity
    return B, S


def boundary_matrix(stance_time: float, flight_time: float) -> FloatArray:
    """Return B_χ of (6.18), shape (5, 6).

    The fourth row is the *acceleration* at take-off, t_χ̈(T_s): the text and (6.23) ask
    for zero horizontal force at both ends; the printed (6.18) shows t_χ̇ there, a typo.
    """
    return _takeoff_rows(stance_time, flight_time)[0]


def intersection_map(vertical: VerticalPlan, floor: float, t: float) -> FloatArray:
    """Return d_χ(t) of (6.26), shape (6,): χ_int(t) = d_χ(t)ᵀ p_χ for p_χ of form (6.23)."""
    T, p = vertical.stance_time, vertical.null_parameter
    z_td, zd_td = vertical.coefficients[0], vertical.coefficients[1]
    beta = z_td - floor + zd_td * t - 0.5 * GRAVITY * t**2 - 2.0 * p * T * t**3 + p * t**4
    return np.array([1.0, t, 0.0, t**3, t**4 - beta / p, t**5 - 5.0 * beta / (3.0 * p) * (t + T)])


def mean_intersection_map(vertical: VerticalPlan, floor: float) -> FloatArray:
    """Return e_χ of (6.28), shape (6,): the stance mean of d_χ(t) (6.27)."""
    T, p = vertical.stance_time, vertical.null_parameter
    z_td, zd_td, g = vertical.coefficients[0], vertical.coefficients[1], GRAVITY
    return np.array(
        [
            1.0,
            T / 2.0,
            0.0,
            T**3 / 4.0,
            (floor - z_td - zd_td * T / 2.0 + g * T**2 / 6.0) / p + T**4 / 2.0,
            5.0 * T / (2.0 * p) * (floor - z_td - 5.0 * zd_td * T / 9.0 + 7.0 * g * T**2 / 36.0)
            + 19.0 * T**5 / 18.0,
        ]
    )


_MOMENT_POWERS = np.add.outer(np.arange(5), np.arange(5)) + 2
"""Powers of T_s in the entries of T_χ (6.34)."""
_MOMENT_NUMERATORS = np.array(
    [
        [1, 1, 3, 1, 5],
        [1, 4, 1, 8, 5],
        [3, 1, 9, 3, 5],
        [1, 8, 3, 16, 1],
        [5, 5, 5, 1, 25],
    ],
    dtype=np.float64,
)
_MOMENT_DENOMINATORS = np.array(
    [
        [12, 12, 40, 15, 84],
        [12, 45, 12, 105, 72],
        [40, 12, 112, 40, 72],
        [15, 105, 40, 225, 15],
        [84, 72, 72, 15, 396],
    ],
    dtype=np.float64,
)
"""T_χ (6.34) = numerators · T_s^powers / denominators, entry by entry."""


def spread_matrix(vertical: VerticalPlan, floor: float) -> FloatArray:
    """Return M_χ = Φ T Φᵀ (6.32)–(6.34), shape (6, 6): the mean-square spread pᵀ M p."""
    T, p = vertical.stance_time, vertical.null_parameter
    z_td, zd_td, g = vertical.coefficients[0], vertical.coefficients[1], GRAVITY
    v1 = floor - z_td - zd_td * T
    v2 = g * T / 2.0 - zd_td
    v3 = 2.0 * p * T**2 + g / 2.0
    c = 5.0 / (3.0 * p)
    Phi = np.array(
        [
            [0.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0, 0.0],
            [-zd_td / p, g / (2.0 * p), 2.0 * T, 0.0, 0.0],
            [c * v1, c * v2, c * v3, 5.0 * T / 3.0, -2.0 / 3.0],
        ]
    )  # (6.33)
    Tf = _MOMENT_NUMERATORS * T**_MOMENT_POWERS / _MOMENT_DENOMINATORS  # (6.34)
    return Phi @ Tf @ Phi.T


@dataclass(frozen=True)
class StanceMaps:
    """Linear maps of one stance, per horizontal axis.

    Attributes
    ----------
    touchdown_map
        A_TD,χ (6.37), shape (6, 2): p_χ from the touch-down state τ = [χ_TD, χ̇_TD].
    foot_map
        e_χ^⊕ (6.37), shape (6,): p_χ from the foot position (mean intersection).
    next_touchdown
        S (6.39), shape (2, 6): the next touch-down state from p_χ.
    mean_intersection
        e_χ (6.28), shape (6,).
    focusing
        Ω_χ B_χ⁺ (6.36), shape (6, 5): p_χ from the boundary values b_χ.
    spread
        M_χ (6.32), shape (6, 6).
    """

    touchdown_map: FloatArray
    foot_map: FloatArray
    next_touchdown: FloatArray
    mean_intersection: FloatArray
    focusing: FloatArray
    spread: FloatArray

    def parameters(self, touchdown: FloatArray, foot: float) -> FloatArray:
        """Return p_χ = A_TD τ + e^⊕ χ_foot (6.38) [m, m/s, ...], shape (6,)."""
        return self.touchdown_map @ touchdown + self.foot_map * foot


def stance_maps(vertical: VerticalPlan, floor: float, flight_time: float) -> StanceMaps:
    """Return the maps (6.36)–(6.39) of a stance with ``vertical`` plan over ``floor`` [m].

    ``flight_time`` [s] is T_f of the flight that follows, from the vertical take-off.

    (6.36) takes B⁺, but any right inverse G of B (B G = I) gives the same Ω G: Ω removes
    every component along B's null direction r, the only freedom among right inverses.
    G = [B₅⁻¹; 0], with B₅ the first five columns of B (invertible for T_s > 0: its
    determinant is −12 T_s⁴ (T_s + 2 T_f)), is one 5 × 5 inverse that also gives r (6.11),
    where B⁺ would take a singular value decomposition per stance and tick.
    """
    B, S = _takeoff_rows(vertical.stance_time, flight_time)
    B5_inverse = np.linalg.inv(B[:, :ORDER])
    r = np.empty(ORDER + 1)
    r[:ORDER] = -(B5_inverse @ B[:, ORDER])  # (6.11)
    r[ORDER] = 1.0
    M = spread_matrix(vertical, floor)
    G = np.zeros((ORDER + 1, ORDER))
    G[:ORDER] = B5_inverse
    Mr = M @ r  # M is symmetric: rᵀ M = (M r)ᵀ
    Omega_G = G - r[:, None] * (Mr @ G) / float(r @ Mr)  # (6.35)–(6.36)
    e = mean_intersection_map(vertical, floor)
    Omega_Pi, Omega_pi = Omega_G[:, :2], Omega_G[:, 4]
    e_plus = Omega_pi / float(e @ Omega_pi)  # (6.37)
    A_td = Omega_Pi - e_plus[:, None] * (e @ Omega_Pi)
    return StanceMaps(A_td, e_plus, S, e, Omega_G, M)  # S: (6.39)
