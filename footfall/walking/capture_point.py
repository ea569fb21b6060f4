"""The 2D Capture Point of the Linear Inverted Pendulum (Sec. 5.1).

With ω = √(g/(z − p_z)) (5.4), the Capture Point ξ = x + ẋ/ω (5.11) obeys
ξ̇ = ω (ξ − p) (5.13). For constant ZMPs p_i held for T_i, the reference is iterated
backwards from the terminal constraint ξ_end,N−1 = p_N (5.15) and evaluated by (5.16)–(5.17);
the ZMP law (5.19) makes the error decay as ξ̇ − ξ̇_ref = −k_ξ (ξ − ξ_ref) (5.18).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array, as_positive_duration
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY
from footfall.errors import InvalidGainError, InvalidInputError, ShapeMismatchError


def lip_frequency(com_height: float) -> float:
    """Return ω = √(g/(z − p_z)) [1/s] (5.4) for the CoM height ``com_height`` [m] above the ZMP."""
    if not (math.isfinite(com_height) and com_height > 0.0):
        raise InvalidInputError(f"com_height must be positive, got {com_height} m")
    return math.sqrt(GRAVITY / com_height)


class CapturePointSample(NamedTuple):
    """Capture Point reference [m] and its rate [m/s], each shape (2,)."""

    position: FloatArray
    velocity: FloatArray


@dataclass(frozen=True)
class CapturePointPlan:
    """Capture Point references for N constant ZMPs, the last one a terminal constraint.

    Attributes
    ----------
    zmps
        p_ref,1 ... p_ref,N [m], shape (N, 2), N ≥ 2.
    durations
        T_1 ... T_{N−1} [s] that each of the first N − 1 ZMPs is held.
    omega
        ω [1/s].
    """

    zmps: FloatArray
    durations: FloatArray
    omega: float

    def __post_init__(self) -> None:
        zmps = as_array(self.zmps, "zmps", shape=(None, 2))
        durations = as_array(self.durations, "durations", shape=(None,))
        if zmps.shape[0] < 2 or durations.size != zmps.shape[0] - 1:
            raise ShapeMismatchError("need N >= 2 ZMPs and N - 1 durations")
        for T in durations:
            as_positive_duration(T, "step duration")
        object.__setattr__(self, "zmps", zmps)
        object.__setattr__(self, "durations", durations)

    def initial_capture_points(self) -> FloatArray:
        """Return ξ_ref,ini,i for i = 1 ... N − 1 [m], shape (N − 1, 2), by (5.15)."""
        end = self.zmps[-1]  # terminal constraint: come to rest over p_ref,N
        initial = np.empty((self.durations.size, 2))
        for i in range(self.durations.size - 1, -1, -1):
            p = self.zmps[i]
            end = p + math.exp(-self.omega * self.durations[i]) * (end - p)  # (5.15)
            initial[i] = end
        return initial

    def reference(self, step: int, time_in_step: float) -> CapturePointSample:
        """Return ξ_ref,i(t_i) (5.16) and ξ̇_ref,i(t_i) (5.17) in step ``step`` (0-based)."""
        p = self.zmps[step]
        grow = math.exp(self.omega * time_in_step) * (self.initial_capture_points()[step] - p)
        return CapturePointSample(p + grow, self.omega * grow)


def capture_point_zmp(
    capture_point: npt.ArrayLike,
    reference: CapturePointSample,
    zmp_ref: npt.ArrayLike,
    k_xi: float,
    omega: float,
) -> FloatArray:
    """Return p_des = p_ref,1 + (1 + k_ξ/ω)(ξ − ξ_ref,1) [m] (5.19)."""
    if not k_xi > 0.0:
        raise InvalidGainError(f"k_xi must be positive, got {k_xi}")
    error = as_array(capture_point, "capture_point", (2,)) - reference.position
    return as_array(zmp_ref, "zmp_ref", (2,)) + (1.0 + k_xi / omega) * error
