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

from footfall import _core
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY
from footfall.running.vertical import VerticalPlan

ORDER = 5
"""Horizontal polynomial order: six parameters."""


def _takeoff_rows(stance_time: float, flight_time: float) -> tuple[FloatArray, FloatArray]:
    """Return B_χ of (6.18), shape (5, 6), and S of (6.39), shape (2, 6).

    They share the take-off rows t_χ̇(T_s) and t_χ(T_s) + T_f t_χ̇(T_s) (6.19); the first
    three rows of B are t_χ(0), t_χ̇(0), t_χ̈(0).
    """
    return _core.takeoff_rows(float(stance_time), float(flight_time))


def _vertical(vertical: VerticalPlan, floor: float) -> _core.StanceVertical:
    """Return what the compiled maps need of a vertical plan over ``floor`` [m]."""
    z_td, zd_td = vertical.coefficients[0], vertical.coefficients[1]
    return _core.StanceVertical(
        z_td, zd_td, vertical.stance_time, vertical.null_parameter, float(floor), GRAVITY
    )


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
    """Return e_χ of (6.28), shape (6,): the stance mean of d_χ(t) (6.27).

    With z_TD, ż_TD, p̃_z of the vertical plan,

        e_χ = [1, T/2, 0, T³/4, (z_floor − z_TD − ż_TD T/2 + g T²/6)/p̃_z + T⁴/2,
               5T/(2p̃_z) (z_floor − z_TD − 5ż_TD T/9 + 7g T²/36) + 19T⁵/18].
    """
    return _core.mean_intersection_map(_vertical(vertical, floor))


def spread_matrix(vertical: VerticalPlan, floor: float) -> FloatArray:
    """Return M_χ = Φ T Φᵀ (6.32)–(6.34), shape (6, 6): the mean-square spread pᵀ M p.

    Φ (6.33) maps the reduced parameters to p_χ; T (6.34) holds the moments of the stance,
    entry (i, j) a rational multiple of T_s^(i+j+2).
    """
    return _core.spread_matrix(_vertical(vertical, floor))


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


def stance_maps(vertical: VerticalPlan, floor: float, flight_time: float) -> StanceMaps:
    """Return the maps (6.36)–(6.39) of a stance with ``vertical`` plan over ``floor`` [m].

    ``flight_time`` [s] is T_f of the flight that follows, from the vertical take-off.

    (6.36) takes B⁺, but any right inverse G of B (B G = I) gives the same Ω G: Ω removes
    every component along B's null direction r, the only freedom among right inverses.
    G = [B₅⁻¹; 0], with B₅ the first five columns of B (invertible for T_s > 0: its
    determinant is −12 T_s⁴ (T_s + 2 T_f)), is one 5 × 5 inverse that also gives r (6.11),
    where B⁺ would take a singular value decomposition per stance and tick.
    """
    return StanceMaps(*_core.stance_maps(_vertical(vertical, floor), float(flight_time)))
