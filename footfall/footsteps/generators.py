"""Footstep plan generators: straight, turning, and over a terrain."""

from __future__ import annotations

import numpy as np

from footfall._checks import as_positive_duration
from footfall.errors import InvalidInputError
from footfall.footsteps.footstep import Footstep, Side
from footfall.footsteps.terrain import FlatTerrain, Terrain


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

    The path's centreline starts at ``start`` = (x [m], y [m], heading [rad]); each step
    advances ``step_length`` [m] along it and turns by ``turn_per_step`` [rad] (0 for
    straight walking; step_length 0 turns on the spot). Feet alternate at
    ±``step_width``/2 [m] beside the centreline, starting with a stance footstep of
    ``first_side`` at t = 0; footstep k touches down at k · ``step_duration`` [s]. The
    first and last footsteps are placed beside their neighbours (no advance, no turn), so
    the walk starts and ends with the feet side by side and turns by
    (``steps`` − 2) · ``turn_per_step`` in all.

    Parameters
    ----------
    steps
        Number of footsteps after the first, ≥ 1.
    """
    if steps < 1:
        raise InvalidInputError(f"steps must be at least 1, got {steps}")
    if step_width < 0.0:
        raise InvalidInputError(f"step_width must be >= 0, got {step_width}")
    duration = as_positive_duration(step_duration, "step_duration")
    ground = terrain or FlatTerrain()
    x, y, heading = (float(v) for v in start)
    side = first_side
    footsteps = []
    for k in range(steps + 1):
        if 1 < k < steps:
            heading += 0.5 * turn_per_step
            x += step_length * np.cos(heading)
            y += step_length * np.sin(heading)
            heading += 0.5 * turn_per_step
        lateral = 0.5 * step_width * side.lateral_sign
        fx, fy = x - lateral * np.sin(heading), y + lateral * np.cos(heading)
        footsteps.append(
            Footstep(np.array([fx, fy, ground.height_at(fx, fy)]), side, k * duration, heading)
        )
        side = side.other
    return tuple(footsteps)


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
