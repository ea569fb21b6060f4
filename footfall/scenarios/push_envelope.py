"""Push envelope: the largest push a walking scenario survives, per direction and phase.

Beyond the thesis, for point-mass walking and for whole-body walking in MuJoCo alike. For
each direction (8 horizontal ones and up/down) and each moment of a step (early, mid,
late), the velocity change Δv of a push is bisected between one that the walker survives
and one that it does not. A run counts as survived when the walker has not fallen
``settle_time`` after the push. Runs are spread over the local cores.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.scenarios.walking import WalkingScenario, run_walking_scenario
from footfall.scenarios.whole_body import WholeBodyWalkScenario, run_whole_body_walk
from footfall.sim import Push

PHASES = {"early": 0.2, "mid": 0.5, "late": 0.8}
"""Moments of the step, as fractions of its duration."""


def directions() -> dict[str, FloatArray]:
    """Return the 8 horizontal compass directions (x forward, y left) and up/down."""
    names = (
        "forward",
        "forward-left",
        "left",
        "back-left",
        "back",
        "back-right",
        "right",
        "forward-right",
    )
    result = {
        name: np.array([math.cos(k * math.pi / 4), math.sin(k * math.pi / 4), 0.0])
        for k, name in enumerate(names)
    }
    result["up"] = np.array([0.0, 0.0, 1.0])
    result["down"] = np.array([0.0, 0.0, -1.0])
    return result


@dataclass(frozen=True)
class EnvelopeEntry:
    """The bisection result for one direction and phase.

    Attributes
    ----------
    survived
        Largest velocity change survived [m/s].
    failed
        Smallest velocity change tried that was not survived [m/s]; inf if none failed.
    """

    direction: str
    phase: str
    survived: float
    failed: float


Walk = WalkingScenario | WholeBodyWalkScenario
"""A walking scenario on the point-mass model or on a whole robot in MuJoCo."""


def _survives(scenario: Walk, push: Push, settle_time: float) -> bool:
    duration = min(scenario.duration, push.time + settle_time)
    trial = replace(scenario, perturbations=(*scenario.perturbations, push), duration=duration)
    if isinstance(trial, WholeBodyWalkScenario):
        return not run_whole_body_walk(trial).metrics["fell"]
    return not run_walking_scenario(trial).metrics["fell"]


def _bisect(
    scenario: Walk,
    direction: str,
    unit: FloatArray,
    phase: str,
    push_time: float,
    max_speed: float,
    iterations: int,
    settle_time: float,
) -> EnvelopeEntry:
    low, high = 0.0, max_speed
    if _survives(scenario, Push(push_time, max_speed * unit), settle_time):
        return EnvelopeEntry(direction, phase, max_speed, math.inf)
    for _ in range(iterations):
        mid = 0.5 * (low + high)
        if _survives(scenario, Push(push_time, mid * unit), settle_time):
            low = mid
        else:
            high = mid
    return EnvelopeEntry(direction, phase, low, high)


def push_envelope(
    scenario: Walk,
    step: int | None = None,
    max_speed: float = 3.0,
    iterations: int = 6,
    settle_time: float = 3.0,
    selected_directions: tuple[str, ...] | None = None,
    selected_phases: tuple[str, ...] | None = None,
    workers: int | None = None,
) -> list[EnvelopeEntry]:
    """Return the push envelope of ``scenario`` without its own perturbations.

    Parameters
    ----------
    step
        Index of the footstep during whose stance the push comes; default the middle one.
    max_speed
        Upper end of the bisection [m/s].
    iterations
        Bisection steps: the resolution is max_speed / 2^iterations.
    settle_time
        How long after the push the walker must still stand [s].
    workers
        Processes; default all cores.
    """
    clean = replace(scenario, perturbations=())
    footsteps = clean.footsteps
    index = len(footsteps) // 2 if step is None else step
    if not 0 <= index < len(footsteps) - 1:
        raise InvalidInputError(f"step must lie in [0, {len(footsteps) - 2}], got {index}")
    start = footsteps[index].touchdown_time
    length = footsteps[index + 1].touchdown_time - start
    units = directions()
    chosen = selected_directions or tuple(units)
    moments = selected_phases or tuple(PHASES)
    for name in chosen:
        if name not in units:
            raise InvalidInputError(f"unknown direction {name!r}; choose from {tuple(units)}")
    for name in moments:
        if name not in PHASES:
            raise InvalidInputError(f"unknown phase {name!r}; choose from {tuple(PHASES)}")
    jobs = [
        (clean, d, units[d], p, start + PHASES[p] * length, max_speed, iterations, settle_time)
        for d in chosen
        for p in moments
    ]
    with ProcessPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        futures = [pool.submit(_bisect, *job) for job in jobs]
        return [future.result() for future in futures]
