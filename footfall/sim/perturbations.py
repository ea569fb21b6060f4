"""Unknown perturbations for simulators: force windows and pushes.

A push is an instantaneous change of the CoM velocity, i.e. an impulse m Δv.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array, as_scalar
from footfall._typing import FloatArray
from footfall.errors import InvalidDurationError


@dataclass(frozen=True)
class _TimedForce:
    """A force [N] on the CoM that starts at ``start`` and changes at ``end`` [s]."""

    start: float
    end: float
    force: FloatArray

    def __post_init__(self) -> None:
        object.__setattr__(self, "force", as_array(self.force, "force", (3,)))
        if not as_scalar(self.end, "end") > as_scalar(self.start, "start"):
            raise InvalidDurationError(f"{type(self).__name__} must end after it starts: {self}")


@dataclass(frozen=True)
class ForceWindow(_TimedForce):
    """A constant force [N] on the CoM for ``start`` ≤ t < ``end`` [s]."""


@dataclass(frozen=True)
class ForceRamp(_TimedForce):
    """A force rising linearly from zero at ``start`` to ``force`` [N] at ``end`` [s], then held."""


@dataclass(frozen=True)
class Push:
    """A sudden CoM velocity change [m/s] at ``time`` [s] (>= 0: runs start at t = 0)."""

    time: float
    velocity_change: FloatArray

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "velocity_change", as_array(self.velocity_change, "velocity_change", (3,))
        )
        if not as_scalar(self.time, "time") >= 0.0:
            raise InvalidDurationError(f"a push's time must be >= 0 s, got {self.time} s")


Perturbation = ForceWindow | ForceRamp | Push


def perturbation_force(perturbations: Sequence[Perturbation], t: npt.ArrayLike) -> FloatArray:
    """Return the sum of the perturbation forces acting at time ``t`` [s] [N].

    ``t`` may be an array of times: the result then has a row per time, shape t.shape + (3,).
    """
    times = np.asarray(t, dtype=np.float64)
    total = np.zeros((*times.shape, 3))
    for p in perturbations:
        if isinstance(p, ForceWindow):
            total += ((p.start <= times) & (times < p.end))[..., np.newaxis] * p.force
        elif isinstance(p, ForceRamp):
            share = np.minimum((times - p.start) / (p.end - p.start), 1.0)
            total += np.where(times >= p.start, share, 0.0)[..., np.newaxis] * p.force
    return total


def pushes_between(perturbations: Sequence[Perturbation], t0: float, t1: float) -> FloatArray:
    """Return the summed velocity change [m/s] of the pushes with t0 ≤ time < t1."""
    total = np.zeros(3)
    for p in perturbations:
        if isinstance(p, Push) and t0 <= p.time < t1:
            total += p.velocity_change
    return total


def last_perturbation_time(perturbations: Sequence[Perturbation]) -> float | None:
    """Return when the last perturbation ends [s], or None without perturbations."""
    ends = [p.time if isinstance(p, Push) else p.end for p in perturbations]
    return max(ends) if ends else None
