"""The largest permanent downward force a point-mass runner withstands (thesis Sec. 6.8.1).

The thesis reports 750 N, 1.5 times the weight of its 50 kg runner: beyond it the CoM hits
the ground. Here the force is switched on at ``start`` and held; the runner must still run
``hold`` seconds later. The magnitude is bisected.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from footfall.scenarios.running import RunningScenario, run_running_scenario
from footfall.sim import ForceWindow


@dataclass(frozen=True)
class DownForceResult:
    """Largest force survived and smallest force that was not [N] (inf if none failed)."""

    survived: float
    failed: float


def _survives(scenario: RunningScenario, force: float, start: float, hold: float) -> bool:
    window = ForceWindow(start, start + hold + 1.0, np.array([0.0, 0.0, -force]))
    variant = replace(scenario.variants[0], name=f"{force:.0f} N", perturbations=(window,))
    trial = replace(scenario, variants=(variant,), duration=start + hold)
    return not run_running_scenario(trial).runs[0].metrics["fell"]


def max_down_force(
    scenario: RunningScenario,
    upper: float = 2000.0,
    iterations: int = 8,
    start: float = 2.0,
    hold: float = 4.0,
    progress: Callable[[float, bool], None] | None = None,
) -> DownForceResult:
    """Bisect the permanent downward force [N] on the scenario's first variant.

    The scenario's own perturbations are dropped. ``progress`` is told each force tried
    and whether it was survived.
    """
    low, high = 0.0, upper
    if _survives(scenario, upper, start, hold):
        return DownForceResult(upper, float("inf"))
    for _ in range(iterations):
        mid = 0.5 * (low + high)
        survived = _survives(scenario, mid, start, hold)
        if progress is not None:
            progress(mid, survived)
        low, high = (mid, high) if survived else (low, mid)
    return DownForceResult(low, high)
