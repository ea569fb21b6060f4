"""Footstep targeting over a multi-stance preview (thesis Sec. 6.4.3).

The BID preview chains N ≥ 2 stances. Vertically each stance aims at the apex above the next
floor (6.15)–(6.17), the last at rest (ż_TO,N = 0), and the flights between them follow from
the take-offs (6.5)–(6.6). Horizontally, per axis, each stance's parameters are
p_i = A_TD,i τ_i + e_i^⊕ χ_foot,i (6.38) and the next touch-down is τ_{i+1} = S_i p_i (6.39).
Chaining them, p_N is affine in τ₁ and the footholds (6.40), and so is the last take-off
velocity (:func:`terminal_velocity_map`); the terminal constraint χ̇_TO,N = 0 (6.41) then
fixes the first foothold, the control variable, while all later footholds are the desired
ones (6.42) — or, where the first must not cross the other leg, any one foothold given the
rest. The compiled core chains the preview, its maps and parameters.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY
from footfall.errors import InvalidInputError
from footfall.running.horizontal import StanceMaps
from footfall.running.vertical import VerticalPlan


@dataclass(frozen=True)
class PreviewedStance:
    """One stance of the preview.

    Attributes
    ----------
    vertical
        Its vertical plan.
    floor
        z_floor,i [m], the height of its foothold.
    flight_time
        T_f,i [s] of the flight after it (0 for the last stance, which ends at rest).
    maps
        Its horizontal maps (6.36)–(6.39).
    """

    vertical: VerticalPlan
    floor: float
    flight_time: float
    maps: StanceMaps


def vertical_preview(
    touchdown_height: float,
    touchdown_velocity: float,
    floors: npt.ArrayLike,
    stance_times: npt.ArrayLike,
    touchdown_offset: npt.ArrayLike,
    apex_offset: float,
) -> tuple[PreviewedStance, ...]:
    """Return the chained stances of the preview, vertical plans first (Sec. 6.4.1).

    Parameters
    ----------
    touchdown_height, touchdown_velocity
        z_TD,1 [m] and ż_TD,1 [m/s] of the first stance.
    floors
        z_floor,i [m] of the N previewed footholds.
    stance_times
        T_s,i [s], shape (N,).
    touchdown_offset
        Δz_TD [m] above the floor of the touch-downs on stances 2 ... N: a scalar or
        shape (N − 1,) (leg length control (6.53) lowers them one by one).
    apex_offset
        Δz_apex,des [m] above the floor.
    """
    z_floor = as_array(floors, "floors", (None,))
    T_s = as_array(stance_times, "stance_times", (z_floor.size,))
    if z_floor.size < 2:
        raise InvalidInputError("the BID preview needs at least two stances")
    offsets = np.broadcast_to(as_array(touchdown_offset, "touchdown_offset"), (z_floor.size - 1,))
    if not np.all(apex_offset > offsets):
        raise InvalidInputError(
            f"the apex ({apex_offset} m) must lie above the touch-down height ({offsets} m)"
        )
    chain = _core.vertical_preview(
        float(touchdown_height),
        float(touchdown_velocity),
        z_floor,
        T_s,
        np.ascontiguousarray(offsets),
        float(apex_offset),
        GRAVITY,
    )
    return tuple(
        PreviewedStance(VerticalPlan(p_z, T, p), floor, flight, StanceMaps(*maps))
        for p_z, T, p, floor, flight, maps in chain
    )


class TerminalVelocityMap(NamedTuple):
    """χ̇_TO,N = touchdownᵀ τ₁ + footᵀ χ_foot of a preview, per horizontal axis (6.40)–(6.41).

    Chaining p_i = A_TD,i τ_i + e_i^⊕ χ_foot,i (6.38) and τ_{i+1} = S_i p_i (6.39) makes the
    last stance's take-off velocity linear in the first touch-down state and the footholds;
    the rows are the same for x and y (the horizontal maps do not depend on the axis).

    Attributes
    ----------
    touchdown
        Row of τ₁ = [χ_TD,1, χ̇_TD,1] [1/s, 1], shape (2,).
    foot
        Row of the footholds χ_foot,1 ... χ_foot,N [1/s], shape (N,).
    """

    touchdown: FloatArray
    foot: FloatArray

    def foothold(self, touchdown: FloatArray, feet: FloatArray, index: int) -> float:
        """Return χ_foot,index [m] that makes χ̇_TO,N = 0 with the other ``feet`` [m] held.

        ``touchdown`` is τ₁ [m, m/s]; ``feet`` has shape (N,), its entry ``index`` ignored.
        """
        return _core.terminal_foothold(
            self.touchdown, self.foot, np.asarray(touchdown, dtype=np.float64), feet, index
        )


def terminal_velocity_map(stances: tuple[PreviewedStance, ...]) -> TerminalVelocityMap:
    """Return the rows of χ̇_TO,N in τ₁ and the footholds (6.40)–(6.41).

    Backwards from h_N = t_χ̇(T_s,N)ᵀ: h_i = h_{i+1} A_TD,i+1 S_i, so that the foot row is
    h_i e_i^⊕ and the touch-down row h_1 A_TD,1.
    """
    maps = [stance.maps for stance in stances]
    return TerminalVelocityMap(*_core.terminal_velocity_map(maps, stances[-1].vertical.stance_time))


def first_foothold(
    stances: tuple[PreviewedStance, ...], touchdown: npt.ArrayLike, desired_feet: npt.ArrayLike
) -> float:
    """Return χ_foot,1 (6.42) [m] for one horizontal axis.

    Parameters
    ----------
    touchdown
        τ_χ,1 = [χ_TD,1, χ̇_TD,1] [m, m/s].
    desired_feet
        χ_foot,des,i [m] of stances 2 ... N, shape (N − 1,).
    """
    tau = as_array(touchdown, "touchdown", (2,))
    feet = as_array(desired_feet, "desired_feet", (len(stances) - 1,))
    return terminal_velocity_map(stances).foothold(tau, np.concatenate(([0.0], feet)), 0)


def horizontal_parameters(
    stances: tuple[PreviewedStance, ...], touchdown: npt.ArrayLike, feet: npt.ArrayLike
) -> FloatArray:
    """Return p_χ,i of every stance, shape (N, 6), by alternating (6.38) and (6.39)."""
    tau = as_array(touchdown, "touchdown", (2,))
    footholds = as_array(feet, "feet", (len(stances),))
    maps = [stance.maps for stance in stances]
    parameters: FloatArray = _core.horizontal_parameters(maps, tau[None], footholds[:, None])[0]
    return parameters
