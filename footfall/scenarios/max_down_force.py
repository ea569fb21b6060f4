"""The largest permanent downward force a point-mass runner withstands (thesis Sec. 6.8.1).

The thesis reports 750 N, 1.5 times the weight of its 50 kg runner: beyond it the CoM hits
the ground. Here the force is switched on at ``start`` and held; the runner must still run
``hold`` seconds later. The magnitude is bisected by
:func:`~footfall.scenarios.bisection.bisect_limit`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from footfall.scenarios.bisection import Bracket, bisect_limit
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
    start: float = 2.0,
    hold: float = 4.0,
    progress: Callable[[float, bool], None] | None = None,
) -> Bracket:
    """Bisect the permanent downward force [N] on the scenario's first variant.

    The scenario's own perturbations are dropped. ``progress`` is told each force tried
    and whether it was survived.
    """
    return bisect_limit(
        lambda force: survives_down_force(scenario, force, start, hold), upper, iterations, progress
    )
