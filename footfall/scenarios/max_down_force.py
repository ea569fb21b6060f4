"""The largest permanent downward force a point-mass runner withstands (thesis Sec. 6.8.1).

The thesis reports 750 N, 1.5 times the weight of its 50 kg runner: beyond it the CoM hits
the ground. Here the force is switched on at ``start`` (4 s, as in Fig. 6.10) and held; the
runner must still run ``hold`` seconds later (4 s, Fig. 6.10's). The stance time the
thesis does not state decides the limit (docs/max-down-force.md). The magnitude is bisected by
:func:`~footfall.scenarios.bisection.bisect_limit`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from footfall._checks import as_positive_duration
from footfall.errors import InvalidInputError
from footfall.scenarios.bisection import Bracket, bisect_limit, check_bounds
from footfall.scenarios.running import RunningScenario
from footfall.sim import ForceWindow


def survives_down_force(scenario: RunningScenario, force: float, start: float, hold: float) -> bool:
    """Return whether the first variant still runs ``hold`` [s] after ``force`` [N] came on."""
    window = ForceWindow(start, start + hold + 1.0, np.array([0.0, 0.0, -force]))
    variant = replace(scenario.variants[0], name=f"{force:.0f} N", perturbations=(window,))
    trial = replace(scenario, variants=(variant,), duration=start + hold)
    return not trial.run().metrics["fell"]


def max_down_force(
    scenario: RunningScenario,
    upper: float = 2000.0,
    iterations: int = 8,
    start: float = 4.0,
    hold: float = 4.0,
    progress: Callable[[float, bool], None] | None = None,
) -> Bracket:
    """Bisect the permanent downward force [N] on the scenario's first variant.

    The scenario's own perturbations are dropped. ``progress`` is told each force tried
    and whether it was survived.

    Raises
    ------
    InvalidInputError
        Before any simulation: ``upper`` [N] is not positive and finite (a negative bound
        would "survive" a force pulling the runner up), ``iterations`` is negative, or
        ``start`` or ``hold`` [s] is not a positive duration.
    """
    if not (math.isfinite(upper) and upper > 0.0):
        raise InvalidInputError(
            f"max-down-force: the upper bound must be a positive, finite force [N], got {upper}"
        )
    check_bounds(upper, iterations)
    as_positive_duration(start, "max-down-force start")
    as_positive_duration(hold, "max-down-force hold")
    return bisect_limit(
        lambda force: survives_down_force(scenario, force, start, hold), upper, iterations, progress
    )
