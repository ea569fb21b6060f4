"""Signals between the controller and the world, tick by tick: delays and first-order lags.

A :class:`DelayLine` returns what it was given a whole number of ticks earlier; a
:class:`TorqueResponse` is a motor's: the commanded torque delayed, then through a
first-order lag T τ̇ = τ_cmd − τ. Over tick k the command is held (zero-order hold), and
the torque the world receives for that tick is the lag's exact state at its end:

.. math::

    τ_k = τ_{k-1} + (1 - e^{-Δt/T}) (τ_{cmd,k} - τ_{k-1}),

which tends to τ_cmd,k as T → 0.

Both start at rest on their first input: as if it had been held since before t = 0 (a
robot standing under its controller when the run begins).
"""

from __future__ import annotations

import math
from collections import deque
from typing import Generic, TypeVar

import numpy as np
import numpy.typing as npt

from footfall._typing import FloatArray
from footfall.errors import InvalidInputError

S = TypeVar("S")


def whole_ticks(duration: float, dt: float, name: str) -> int:
    """Return ``duration`` [s] in ticks of ``dt`` [s].

    Raises
    ------
    InvalidInputError
        ``duration`` is negative or not a whole number of ticks.
    """
    ticks = round(duration / dt)
    if duration < 0.0 or abs(ticks * dt - duration) > 1e-9:
        raise InvalidInputError(
            f"{name} must be a whole number of {dt * 1e3:g} ms ticks, got {duration * 1e3:g} ms"
        )
    return ticks


class DelayLine(Generic[S]):
    """Returns each input ``ticks`` calls later; until then, the first input."""

    def __init__(self, ticks: int) -> None:
        if ticks < 0:
            raise InvalidInputError(f"a delay needs ticks >= 0, got {ticks}")
        self.ticks = ticks
        self._queue: deque[S] = deque()

    def __call__(self, value: S) -> S:
        """Push this tick's ``value``; return the one of ``ticks`` ticks ago."""
        if not self._queue:
            self._queue.extend([value] * self.ticks)
        self._queue.append(value)
        return self._queue.popleft()


class TorqueResponse:
    """The motors' torque for a commanded one: delayed ``delay`` [s], then lagged T [s].

    Parameters
    ----------
    delay
        Pure delay [s], a whole number of ticks.
    time_constant
        T [s] of the first-order response; 0: none.
    dt
        Tick [s].
    """

    def __init__(self, delay: float, time_constant: float, dt: float) -> None:
        if not (math.isfinite(time_constant) and time_constant >= 0.0):
            raise InvalidInputError(f"a torque time constant must be >= 0, got {time_constant}")
        self._delay: DelayLine[FloatArray] = DelayLine(whole_ticks(delay, dt, "torque delay"))
        self._blend = 1.0 - math.exp(-dt / time_constant) if time_constant > 0.0 else 1.0
        self._torque: FloatArray | None = None

    def __call__(self, commanded: npt.ArrayLike) -> FloatArray:
        """Return the torque [N m] the motors exert this tick for this tick's command."""
        delayed = self._delay(np.array(commanded, dtype=float))
        if self._torque is None:
            self._torque = delayed.copy()
        else:
            self._torque = self._torque + self._blend * (delayed - self._torque)
        return self._torque
