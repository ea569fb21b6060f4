"""Terrain as a height function z = h(x, y) in the world frame.

Every terrain evaluates element-wise on arrays, so a plot or a ray intersection can sample
many points at once.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.interpolate import RegularGridInterpolator

from footfall._checks import as_array, as_increasing_times, as_scalar
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError, ShapeMismatchError


class Terrain(ABC):
    """A ground surface z = h(x, y) [m]."""

    @abstractmethod
    def height(self, x: npt.ArrayLike, y: npt.ArrayLike) -> FloatArray:
        """Return the ground height [m] at world coordinates ``x``, ``y`` [m] (broadcast)."""

    def height_at(self, x: float, y: float) -> float:
        """Return the ground height [m] at one point."""
        return float(self.height(x, y))

    def uniform_height(self) -> float | None:
        """Return the height [m] of a ground that has one everywhere, else None."""
        return None

    def intersect_ray(
        self, origin: npt.ArrayLike, through: npt.ArrayLike, max_distance: float = 10.0
    ) -> FloatArray:
        """Return where the ray from ``origin`` through ``through`` first meets the ground.

        The ray is sampled every 1 cm and the first crossing refined by bisection.

        Raises
        ------
        InvalidInputError
            The origin is below the ground, or the ray does not reach it within
            ``max_distance`` [m].
        """
        start = as_array(origin, "origin", shape=(3,))
        direction = as_array(through, "through", shape=(3,)) - start
        length = float(np.linalg.norm(direction))
        if length == 0.0:
            raise InvalidInputError("the ray needs two distinct points")
        direction /= length
        if start[2] < self.height_at(start[0], start[1]):
            raise InvalidInputError(f"ray origin {start} lies below the ground")
        distances = np.arange(0.0, max_distance + 0.01, 0.01)
        points = start + distances[:, None] * direction
        above = points[:, 2] - self.height(points[:, 0], points[:, 1])
        crossing = np.nonzero(above <= 0.0)[0]
        if crossing.size == 0:
            raise InvalidInputError(f"the ray from {start} does not reach the ground")
        high, low = distances[max(crossing[0] - 1, 0)], distances[crossing[0]]
        for _ in range(40):
            mid = 0.5 * (high + low)
            p = start + mid * direction
            if p[2] - self.height_at(p[0], p[1]) > 0.0:
                high = mid
            else:
                low = mid
        p = start + low * direction
        return np.array([p[0], p[1], self.height_at(p[0], p[1])])


@dataclass(frozen=True)
class FlatTerrain(Terrain):
    """A horizontal floor at ``elevation`` [m]."""

    elevation: float = 0.0

    def height_at(self, x: float, y: float) -> float:
        """Return the floor height."""
        return float(self.elevation)

    def uniform_height(self) -> float | None:
        """Return the floor height; None for a subclass whose own height may vary.

        A subclass that overrides :meth:`height` or :meth:`height_at` describes another
        ground: what is compiled for one height (the joystick's footholds) must ask it.
        """
        cls = type(self)
        if cls.height is not FlatTerrain.height or cls.height_at is not FlatTerrain.height_at:
            return None
        return float(self.elevation)

    def height(self, x: npt.ArrayLike, y: npt.ArrayLike) -> FloatArray:
        """Return the constant floor height."""
        return np.full(np.broadcast(np.asarray(x), np.asarray(y)).shape, float(self.elevation))


@dataclass(frozen=True)
class StairsTerrain(Terrain):
    """Steps along the world x axis: height ``levels[i]`` between ``edges[i-1]`` and ``edges[i]``.

    Attributes
    ----------
    edges
        x positions of the step edges [m], increasing, shape (n,).
    levels
        Heights [m], shape (n + 1,): before the first edge, between edges, after the last.
    """

    edges: tuple[float, ...]
    levels: tuple[float, ...]

    def __post_init__(self) -> None:
        edges = as_increasing_times(self.edges, "edges")
        levels = as_array(self.levels, "levels", shape=(None,))
        if levels.size != edges.size + 1:
            raise ShapeMismatchError(
                f"{edges.size} edges need {edges.size + 1} levels, got {levels.size}"
            )

    @classmethod
    def from_rises(cls, first_edge: float, tread: float, rises: npt.ArrayLike) -> StairsTerrain:
        """Return stairs whose consecutive height changes are ``rises`` [m] (Fig. 5.12).

        Raises
        ------
        InvalidInputError
            ``tread`` [m] is not positive.
        """
        if not as_scalar(tread, "tread") > 0.0:
            raise InvalidInputError(f"a stair tread must be positive, got {tread} m")
        r = as_array(rises, "rises", shape=(None,))
        edges = tuple(float(first_edge + tread * i) for i in range(r.size))
        levels = tuple(float(v) for v in np.concatenate(([0.0], np.cumsum(r))))
        return cls(edges, levels)

    def height(self, x: npt.ArrayLike, y: npt.ArrayLike) -> FloatArray:
        """Return the level of the tread under each point."""
        xs = np.broadcast_to(np.asarray(x, dtype=float), np.broadcast(x, y).shape)
        return np.asarray(self.levels)[np.searchsorted(self.edges, xs, side="right")]


@dataclass(frozen=True)
class CraterTerrain(Terrain):
    """A round crater like that of Fig. 5.9: a rim up to +50 cm around a bowl down to −10 cm.

    The height is a smooth (C1) function of the distance r from the centre: cosine blends
    from ``floor`` at the centre up to ``rim`` at ``rim_radius`` and back to 0 at
    ``outer_radius``.
    """

    center: tuple[float, float] = (3.5, 0.0)
    rim: float = 0.5
    floor: float = -0.1
    rim_radius: float = 1.5
    outer_radius: float = 3.0

    def __post_init__(self) -> None:
        if not 0.0 < self.rim_radius < self.outer_radius:
            raise InvalidInputError("crater radii must satisfy 0 < rim_radius < outer_radius")

    def height_at(self, x: float, y: float) -> float:
        """Return the crater surface height at one point (scalar fast path)."""
        r = math.hypot(x - self.center[0], y - self.center[1])
        if r < self.rim_radius:
            return self.floor + (self.rim - self.floor) * 0.5 * (
                1 - math.cos(math.pi * r / self.rim_radius)
            )
        ramp = min((r - self.rim_radius) / (self.outer_radius - self.rim_radius), 1.0)
        return self.rim * 0.5 * (1 + math.cos(math.pi * ramp))

    def height(self, x: npt.ArrayLike, y: npt.ArrayLike) -> FloatArray:
        """Return the crater surface height."""
        r = np.hypot(np.asarray(x, dtype=float) - self.center[0], np.asarray(y) - self.center[1])
        inner = self.floor + (self.rim - self.floor) * 0.5 * (
            1 - np.cos(np.pi * r / self.rim_radius)
        )
        ramp = np.clip((r - self.rim_radius) / (self.outer_radius - self.rim_radius), 0.0, 1.0)
        outer = self.rim * 0.5 * (1 + np.cos(np.pi * ramp))
        return np.where(r < self.rim_radius, inner, outer)


class HeightMapTerrain(Terrain):
    """A height map on a regular grid, bilinear between samples, held at the border.

    Parameters
    ----------
    x, y
        Grid coordinates [m], increasing, shapes (nx,) and (ny,).
    heights
        Heights [m], shape (nx, ny).
    """

    def __init__(self, x: npt.ArrayLike, y: npt.ArrayLike, heights: npt.ArrayLike) -> None:
        self._x = as_increasing_times(x, "x")
        self._y = as_increasing_times(y, "y")
        grid = as_array(heights, "heights", shape=(self._x.size, self._y.size))
        self._interpolate = RegularGridInterpolator((self._x, self._y), grid, method="linear")

    def height(self, x: npt.ArrayLike, y: npt.ArrayLike) -> FloatArray:
        """Return the interpolated height."""
        xs, ys = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        points = np.stack(
            (np.clip(xs, self._x[0], self._x[-1]), np.clip(ys, self._y[0], self._y[-1])), -1
        )
        return np.asarray(self._interpolate(points), dtype=np.float64).reshape(xs.shape)


class SteppingStonesTerrain(Terrain):
    """Square stones over a pit: each stone (x, y, top z, half side) [m]; ``pit`` elsewhere."""

    def __init__(self, stones: npt.ArrayLike, pit: float = -1.0) -> None:
        self.stones = as_array(stones, "stones", shape=(None, 4))
        if np.any(self.stones[:, 3] <= 0.0):
            raise InvalidInputError("every stone needs a positive half side")
        self.pit = float(pit)

    def height(self, x: npt.ArrayLike, y: npt.ArrayLike) -> FloatArray:
        """Return the top of the highest stone under each point, or the pit."""
        xs, ys = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        result = np.full(xs.shape, self.pit)
        for cx, cy, top, half in self.stones:
            on = (np.abs(xs - cx) <= half) & (np.abs(ys - cy) <= half)
            result = np.where(on, np.maximum(result, top), result)
        return result
