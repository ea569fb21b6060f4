"""Push envelope: the largest push an experiment survives, per direction and moment.

Beyond the thesis, for any experiment whose scenario lists perturbations: point-mass
walking, whole-body walking and standing in MuJoCo alike. For each direction (8 horizontal
ones and up/down) and each moment (a time; for walking, the :data:`PHASES` of a step),
the velocity change Δv of a push is bisected (:func:`~footfall.scenarios.bisection.bisect_limit`)
between one that the robot survives and one that it does not. A run counts as survived
when the robot has not fallen ``settle_time`` after the push. The bisections (one per
direction and moment) run on an :class:`~footfall.scenarios.engine.Engine`: the local
cores by default, or a Dask cluster; the entries come back in the same order, with the
same numbers, either way.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.footsteps import Footstep
from footfall.scenarios.bisection import EnvelopeEntry, bisect_limit, check_bounds
from footfall.scenarios.engine import Engine, open_engine
from footfall.scenarios.experiment import PerturbedExperiment
from footfall.sim import Push

PHASES = {
    "double-support": ("double", 0.5),
    "early-single": ("single", 0.2),
    "mid-single": ("single", 0.5),
    "late-single": ("single", 0.8),
    "pre-touchdown": ("single", 0.95),
}
"""Moments of a step: a share of its double support (from the touchdown) or of its single
support (from the end of the double support to the next touchdown); "pre-touchdown" lies
in the last 10 % before the next foot lands. On point feet, without double support, the
double-support moment is the touchdown."""


P = TypeVar("P", bound=PerturbedExperiment)


def horizontal_directions() -> tuple[str, ...]:
    """Return the names of the 8 horizontal compass directions of :func:`directions`."""
    return tuple(name for name, unit in directions().items() if unit[2] == 0.0)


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


def step_moments(
    footsteps: Sequence[Footstep],
    step: int | None,
    phases: Sequence[str] | None = None,
    double_support: float = 0.0,
) -> dict[str, float]:
    """Return the push times [s] of ``phases`` (default all) in the stance of footstep ``step``.

    ``step`` defaults to the middle footstep; its stance lasts until the next touchdown,
    the first ``double_support`` [s] of it on both feet (:data:`PHASES`).

    Raises
    ------
    InvalidInputError
        A step without a following one, an unknown phase, or a double support as long as
        the step.
    """
    index = len(footsteps) // 2 if step is None else step
    if not 0 <= index < len(footsteps) - 1:
        raise InvalidInputError(f"step must lie in [0, {len(footsteps) - 2}], got {index}")
    chosen = tuple(PHASES) if phases is None else tuple(phases)
    for name in chosen:
        if name not in PHASES:
            raise InvalidInputError(f"unknown phase {name!r}; choose from {tuple(PHASES)}")
    start = footsteps[index].touchdown_time
    length = footsteps[index + 1].touchdown_time - start
    if not 0.0 <= double_support < length:
        raise InvalidInputError(
            f"a double support of {double_support} s leaves no single support in a {length} s step"
        )
    spans = {
        "double": (start, double_support),
        "single": (start + double_support, length - double_support),
    }
    return {
        name: spans[PHASES[name][0]][0] + PHASES[name][1] * spans[PHASES[name][0]][1]
        for name in chosen
    }


def check_directions(names: Sequence[str] | None) -> None:
    """Raise for a name that is not one of :func:`directions` (None: all of them)."""
    units = directions()
    for name in names or ():
        if name not in units:
            raise InvalidInputError(f"unknown direction {name!r}; choose from {tuple(units)}")


def survives(experiment: P, push: Push, settle_time: float) -> bool:
    """Return whether the experiment, with ``push`` added, has not fallen ``settle_time`` later."""
    duration = min(experiment.duration, push.time + settle_time)
    trial = experiment.perturbed((*experiment.perturbations, push), duration)
    return not trial.run().metrics["fell"]


@dataclass(frozen=True)
class _Bisection(Generic[P]):
    """One bisection of a push envelope: a job for an engine."""

    experiment: P
    direction: str
    unit: FloatArray
    phase: str
    push_time: float
    max_speed: float
    iterations: int
    settle_time: float


def _bracket(job: _Bisection[P]) -> EnvelopeEntry:
    """Bisect one direction and moment (module level: an engine pickles it by reference)."""
    limit = bisect_limit(
        lambda speed: survives(
            job.experiment, Push(job.push_time, speed * job.unit), job.settle_time
        ),
        job.max_speed,
        job.iterations,
    )
    return EnvelopeEntry(job.direction, job.phase, limit.survived, limit.failed)


def push_envelope(
    experiment: P,
    moments: Mapping[str, float],
    max_speed: float = 3.0,
    iterations: int = 6,
    settle_time: float = 3.0,
    selected_directions: Sequence[str] | None = None,
    workers: int | None = None,
    engine: Engine | None = None,
    finished: Callable[[EnvelopeEntry], None] | None = None,
) -> list[EnvelopeEntry]:
    """Return the push envelope of ``experiment`` without its own perturbations.

    Parameters
    ----------
    moments
        Name → push time [s] (see :func:`step_moments`).
    max_speed
        Upper end of the bisection [m/s].
    iterations
        Bisection steps: the resolution is max_speed / 2^iterations.
    settle_time
        How long after the push the robot must still stand [s].
    selected_directions
        Names from :func:`directions`; default all ten.
    workers
        Local processes when no ``engine`` is given; default all cores (1: this process).
    engine
        Where the bisections run (:func:`~footfall.scenarios.engine.open_engine`), e.g. a
        Dask cluster; it stays open for the caller's next envelope.
    finished
        Told each entry as its bisection finishes (in finishing order).

    Returns
    -------
    list[EnvelopeEntry]
        One per direction and moment, directions outermost, whatever the engine.

    Raises
    ------
    InvalidInputError
        An unknown direction, or a bad bisection bound or iteration count.
    """
    clean = experiment.perturbed((), experiment.duration)
    units = directions()
    check_directions(selected_directions)
    chosen = tuple(selected_directions or units)
    check_bounds(max_speed, iterations)  # here, not in a worker
    jobs = [
        _Bisection(clean, d, units[d], phase, time, max_speed, iterations, settle_time)
        for d in chosen
        for phase, time in moments.items()
    ]

    def tell(index: int, entry: EnvelopeEntry) -> None:
        if finished is not None:
            finished(entry)

    if engine is not None:
        return engine.map(_bracket, jobs, tell)
    with open_engine(workers) as local:
        return local.map(_bracket, jobs, tell)
