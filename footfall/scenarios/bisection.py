"""One bisection for every envelope: the largest perturbation a run survives.

Pushes while walking or standing, a permanent downward force while running: each asks
"does the robot still stand after a perturbation of size s?" for s in [0, upper]. The
answer is assumed monotone in s; :func:`bisect_limit` brackets the threshold between the
largest size survived and the smallest that was not.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from footfall.errors import InvalidInputError


@dataclass(frozen=True)
class Bracket:
    """Largest size survived and smallest size that was not (inf if ``upper`` survived).

    Units are the perturbation's: [m/s] of velocity change for a push, [N] for a force.
    """

    survived: float
    failed: float


@dataclass(frozen=True)
class EnvelopeEntry:
    """A push envelope's bracket for one direction and moment of the step.

    ``phase`` is the moment's name (a step phase of ``push_envelope.PHASES``, or
    "standing"); ``survived`` and ``failed`` are velocity changes [m/s] (``failed`` inf if
    none failed).
    """

    direction: str
    phase: str
    survived: float
    failed: float


def check_bounds(upper: float, iterations: int) -> None:
    """Raise unless ``upper`` is positive and finite and ``iterations`` is not negative."""
    if not (math.isfinite(upper) and upper > 0.0):
        raise InvalidInputError(f"the bisection's upper bound must be positive, got {upper}")
    if iterations < 0:
        raise InvalidInputError(f"bisection iterations must be >= 0, got {iterations}")


def bisect_limit(
    survives: Callable[[float], bool],
    upper: float,
    iterations: int,
    progress: Callable[[float, bool], None] | None = None,
) -> Bracket:
    """Bisect the largest size in [0, ``upper``] that ``survives``, in ``iterations`` halvings.

    ``upper`` is tried first; if it survives, nothing larger is looked for. ``progress`` is
    told each size tried and whether it survived.

    Raises
    ------
    InvalidInputError
        ``upper`` is not positive and finite, or ``iterations`` is negative.
    """
    check_bounds(upper, iterations)

    def tried(size: float) -> bool:
        result = survives(size)
        if progress is not None:
            progress(size, result)
        return result

    if tried(upper):
        return Bracket(upper, math.inf)
    low, high = 0.0, upper
    for _ in range(iterations):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if tried(mid) else (low, mid)
    return Bracket(low, high)
