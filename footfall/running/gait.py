"""Kinematically feasible gait parameters (thesis Sec. 6.7).

Nominal gait design (6.47)–(6.52): from the desired flight fraction, the largest stride and
touch-down leg length and the mean speed, find the touch-down height, apex height and
stance time of a periodic gait. Active leg length control (6.53) lowers the touch-down
height of previewed stances whose touch-down leg would be too long.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from footfall import _core
from footfall.centroidal import GRAVITY
from footfall.errors import InvalidGainError


@dataclass(frozen=True)
class GaitDesign:
    """Design targets of Sec. 6.7.1 (the thesis's values for Toro at 5 m/s as defaults).

    Attributes
    ----------
    flight_fraction
        f_flight = T_f/(T_s + T_f) ∈ (0, 1).
    max_stride
        Δx_stride,max [m].
    max_touchdown_leg
        l_leg,TD,max [m].
    nominal_touchdown_height
        Δz_TD,nominal [m].
    nominal_apex_rise
        Δz_TD,apex,nominal [m]: apex above touch-down.
    """

    flight_fraction: float = 0.7
    max_stride: float = 1.4
    max_touchdown_leg: float = 0.86
    nominal_touchdown_height: float = 0.86
    nominal_apex_rise: float = 0.06

    def __post_init__(self) -> None:
        if not 0.0 < self.flight_fraction < 1.0:
            raise InvalidGainError(
                f"flight_fraction must lie in (0, 1), got {self.flight_fraction}"
            )
        for name in (
            "max_stride",
            "max_touchdown_leg",
            "nominal_touchdown_height",
            "nominal_apex_rise",
        ):
            if not getattr(self, name) > 0.0:
                raise InvalidGainError(f"{name} must be positive, got {getattr(self, name)}")


@dataclass(frozen=True)
class GaitParameters:
    """Δz_TD,des [m], Δz_apex,des [m] (both above the floor), T_s [s] and T_f [s]."""

    touchdown_height: float
    apex_height: float
    stance_time: float
    flight_time: float


def design_gait(speed: float, design: GaitDesign) -> GaitParameters:
    """Return the gait for the mean speed ``speed`` [m/s] by (6.47)–(6.52)."""
    g, f = GRAVITY, design.flight_fraction
    v = abs(speed)
    rise = design.nominal_apex_rise
    if v > 0.0:
        rise = min(rise, g / 8.0 * (f * design.max_stride / v) ** 2)  # (6.49), (6.51)
    flight = math.sqrt(8.0 * rise / g)  # (6.47)
    stance = (1.0 - f) / f * flight  # (6.52)
    half_stance_travel = 0.5 * v * stance  # (Δx̂_stride − Δx̂_flight)/2
    max_height = math.sqrt(max(design.max_touchdown_leg**2 - half_stance_travel**2, 0.0))  # (6.50)
    touchdown = min(design.nominal_touchdown_height, max_height)  # (6.51)
    return GaitParameters(touchdown, touchdown + rise, stance, flight)


def adjusted_touchdown_height(
    current: float, desired: float, leg_length: float, max_leg_length: float
) -> float:
    """Return Δz_TD,n+1 = min(Δz_TD,des, (l_max/l_n) Δz_TD,n) [m] (6.53).

    The compiled core's, as the BID preview's leg length control uses it.
    """
    return _core.adjusted_touchdown_height(
        float(current), float(desired), float(leg_length), float(max_leg_length)
    )
