"""CoM dynamics during flight (thesis Sec. 6.3).

In flight the CoM is ballistic, x(t) = x₀ + ẋ₀ t + g t²/2 (6.3), ẋ(t) = ẋ₀ + g t (6.4). The
apex comes after Δt_apex = ż/g (6.5), the touch-down at height z_TD after Δt_TD (6.6), and
the touch-down state follows (6.7). The relative touch-down height is limited by (6.8) so
that the apex stays at least Δ_apex,TD,min above it and (6.6) stays real.

(6.3)–(6.6), (6.8) and (6.14) are computed by the compiled core, whose runner tick
evaluates them in flight.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY, GRAVITY_VECTOR


class CartesianState(NamedTuple):
    """CoM position [m] and velocity [m/s], each shape (3,)."""

    position: FloatArray
    velocity: FloatArray


def ballistic_state(position: npt.ArrayLike, velocity: npt.ArrayLike, t: float) -> CartesianState:
    """Return the CoM state after ``t`` [s] of flight (6.3)–(6.4)."""
    x0 = np.asarray(position, dtype=np.float64)
    v0 = np.asarray(velocity, dtype=np.float64)
    return CartesianState(*_core.ballistic_state(x0, v0, float(t), GRAVITY_VECTOR))


def time_to_apex(vertical_velocity: float) -> float:
    """Return Δt_apex = ż/g [s] (6.5); negative after the apex."""
    return _core.time_to_apex(float(vertical_velocity), GRAVITY)


def apex_height(height: float, vertical_velocity: float) -> float:
    """Return the apex height z + ż²/(2g) [m] of the current flight (6.14)."""
    return _core.apex_height(height, vertical_velocity, GRAVITY)


def time_to_touchdown(height: float, vertical_velocity: float, touchdown_height: float) -> float:
    """Return Δt_TD = Δt_apex + √(Δt_apex² + 2(z − z_TD)/g) [s] (6.6).

    Raises
    ------
    InfeasibleGaitError
        The flight never comes down to ``touchdown_height`` from above it (the apex is below
        it).
    """
    return _core.time_to_touchdown(
        float(height), float(vertical_velocity), float(touchdown_height), GRAVITY
    )


def touchdown_state(
    position: npt.ArrayLike, velocity: npt.ArrayLike, touchdown_height: float
) -> tuple[CartesianState, float]:
    """Return the previewed touch-down state (6.7) and the time until it [s]."""
    x = np.asarray(position, dtype=np.float64)
    v = np.asarray(velocity, dtype=np.float64)
    dt = time_to_touchdown(float(x[2]), float(v[2]), touchdown_height)
    return ballistic_state(x, v, dt), dt


def relative_touchdown_height(
    height: float,
    vertical_velocity: float,
    floor: float,
    desired: float,
    min_apex_clearance: float,
) -> float:
    """Return Δz_TD = min(Δz_TD,des, z − z_floor + ż²/(2g) − Δ_apex,TD,min) [m] (6.8)."""
    return _core.relative_touchdown_height(
        height, vertical_velocity, floor, desired, min_apex_clearance, GRAVITY
    )
