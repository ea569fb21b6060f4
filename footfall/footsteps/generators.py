"""Footstep plan generators: straight, turning, and over a terrain; soles kept apart."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array, as_positive_duration
from footfall._typing import FloatArray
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


SOLE_SHIFT_STEP = 0.002
"""How far a footstep moves outwards per try while its sole is too close [m]."""

MAX_SOLE_SHIFT = 0.1
"""Farthest a footstep moves outwards to keep its sole apart [m]."""


def keep_soles_apart(
    footsteps: Sequence[Footstep],
    sole_corners: npt.ArrayLike,
    gap: float,
    terrain: Terrain | None = None,
) -> tuple[Footstep, ...]:
    """Return the footsteps with each sole at least ``gap`` [m] from the one before it.

    A plan places each foot beside the last at the step width, whatever the soles' size:
    turning on the spot, a toe-out footstep's heel reaches into the standing foot's (two
    Talos soles 17 cm apart at 22.5° overlap by up to 1.1 cm), and with hard friction the
    lifting foot drags the standing one. A footstep whose sole (the convex polygon
    ``sole_corners``, shape (k, 2) or (k, 3), in order around it, sole frame [m]) comes
    closer than ``gap`` to the previous footstep's of the other foot moves outwards along
    its own lateral axis, by :data:`SOLE_SHIFT_STEP` at a time up to
    :data:`MAX_SOLE_SHIFT`, onto the ``terrain`` (None: flat at its height). The first
    two, where the feet stand, stay; footsteps that keep their distance are returned as
    they are.
    """
    corners = as_array(sole_corners, "sole_corners", (None, None))[:, :2]
    placed = list(footsteps[:2])
    for footstep in footsteps[2:]:
        previous = placed[-1]
        if footstep.side is not previous.side:
            standing = _sole_outline(previous.position, previous.yaw, corners)
            outwards = footstep.side.lateral_sign * np.array(
                [-np.sin(footstep.yaw), np.cos(footstep.yaw)]
            )
            shift = 0.0
            while shift < MAX_SOLE_SHIFT and (
                _sole_gap(
                    _sole_outline(footstep.position[:2] + shift * outwards, footstep.yaw, corners),
                    standing,
                )
                < gap
            ):
                shift += SOLE_SHIFT_STEP
            if shift > 0.0:
                x, y = footstep.position[:2] + shift * outwards
                z = footstep.position[2] if terrain is None else terrain.height_at(x, y)
                footstep = footstep.moved_to((x, y, z))
        placed.append(footstep)
    return tuple(placed)


def _sole_outline(position: npt.ArrayLike, yaw: float, corners: FloatArray) -> FloatArray:
    """Return the sole polygon's corners in the world's x, y [m] for a sole at ``position``."""
    c, s = np.cos(yaw), np.sin(yaw)
    rotation = np.array([[c, -s], [s, c]])
    return np.asarray(position)[:2] + corners @ rotation.T


def _sole_gap(a: FloatArray, b: FloatArray) -> float:
    """Return the widest gap [m] between convex polygons ``a`` and ``b`` along their edge normals.

    Never more than their distance; negative where they overlap (separating axes).
    """
    widest = -np.inf
    for polygon in (a, b):
        edges = np.roll(polygon, -1, axis=0) - polygon
        normals = np.stack((edges[:, 1], -edges[:, 0]), axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        pa, pb = a @ normals.T, b @ normals.T
        gaps = np.maximum(pb.min(axis=0) - pa.max(axis=0), pa.min(axis=0) - pb.max(axis=0))
        widest = max(widest, float(gaps.max()))
    return widest
