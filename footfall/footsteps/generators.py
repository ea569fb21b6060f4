"""Footstep plan generators: straight, turning, and over a terrain."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from footfall._checks import as_positive_duration
from footfall.errors import InvalidInputError
from footfall.footsteps.footstep import Footstep, Side
from footfall.footsteps.terrain import FlatTerrain, Terrain


@dataclass(frozen=True)
class PathSegment:
    """``steps`` steps that each advance ``step_length`` [m] and turn ``turn_per_step`` [rad]."""

    steps: int
    step_length: float
    turn_per_step: float = 0.0


def segmented_walk(
    segments: Sequence[PathSegment],
    step_width: float,
    step_duration: float,
    terrain: Terrain | None = None,
    start: tuple[float, float, float] = (0.0, 0.0, 0.0),
    first_side: Side = Side.RIGHT,
) -> tuple[Footstep, ...]:
    """Return footsteps along a path made of segments (curves, straights, turns on the spot).

    The path's centreline starts at ``start`` = (x [m], y [m], heading [rad]). Feet
    alternate at ±``step_width``/2 [m] beside it, starting with a stance footstep of
    ``first_side`` at t = 0 and the other foot beside it; footstep k touches down at
    k · ``step_duration`` [s]. Each segment's steps then advance and turn the centreline
    (half the turn before the advance, half after), and a closing footstep puts the feet
    side by side again. The footsteps are 2 + Σ steps + 1.
    """
    if any(segment.steps < 0 for segment in segments):
        raise InvalidInputError(f"segment steps must be >= 0, got {segments}")
    if step_width < 0.0:
        raise InvalidInputError(f"step_width must be >= 0, got {step_width}")
    duration = as_positive_duration(step_duration, "step_duration")
    ground = terrain or FlatTerrain()
    moves = [(seg.step_length, seg.turn_per_step) for seg in segments for _ in range(seg.steps)]
    x, y, heading = (float(v) for v in start)
    side = first_side
    footsteps = []
    for k, (length, turn) in enumerate([(0.0, 0.0), (0.0, 0.0), *moves, (0.0, 0.0)]):
        heading += 0.5 * turn
        x += length * np.cos(heading)
        y += length * np.sin(heading)
        heading += 0.5 * turn
        lateral = 0.5 * step_width * side.lateral_sign
        fx, fy = x - lateral * np.sin(heading), y + lateral * np.cos(heading)
        footsteps.append(
            Footstep(np.array([fx, fy, ground.height_at(fx, fy)]), side, k * duration, heading)
        )
        side = side.other
    return tuple(footsteps)


def turning_walk(
    steps: int,
    step_length: float,
    step_width: float,
    step_duration: float,
    turn_per_step: float = 0.0,
    terrain: Terrain | None = None,
    start: tuple[float, float, float] = (0.0, 0.0, 0.0),
    first_side: Side = Side.RIGHT,
) -> tuple[Footstep, ...]:
    """Return footsteps along an arc (a straight line for zero turn), on the terrain.

    ``steps`` (≥ 0) is the number of steps, counted as everywhere in footfall: footsteps
    that each advance ``step_length`` [m] and turn ``turn_per_step`` [rad] (step_length 0
    turns on the spot). They follow the two footsteps the feet stand on at the start and
    precede a closing one beside its predecessor, which is not counted: ``steps`` + 3
    footsteps in all, and the walk turns by ``steps`` · ``turn_per_step``. See
    :func:`segmented_walk`.
    """
    if steps < 0:
        raise InvalidInputError(f"steps must be >= 0, got {steps}")
    segment = PathSegment(steps, step_length, turn_per_step)
    return segmented_walk([segment], step_width, step_duration, terrain, start, first_side)


def straight_walk(
    steps: int,
    step_length: float,
    step_width: float,
    step_duration: float,
    terrain: Terrain | None = None,
    start: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> tuple[Footstep, ...]:
    """Return footsteps straight along the start heading; see :func:`turning_walk`."""
    return turning_walk(steps, step_length, step_width, step_duration, 0.0, terrain, start)
