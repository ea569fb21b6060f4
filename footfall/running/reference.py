"""Where the runner should step: a list of footholds, or a joystick velocity reference."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import ClassVar, NamedTuple

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array, as_increasing_times
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.footsteps import FlatTerrain, Footstep, Side, Terrain


class DesiredFoothold(NamedTuple):
    """A desired foothold [m] with the heading of travel there [rad] and its foot."""

    position: FloatArray
    heading: float
    side: Side


class FootholdReference(ABC):
    """Desired footholds of the stances, counted from 0.

    ``depends_on_time`` says whether a foothold depends on its touch-down time: the BID
    preview then asks again at the touch-down times it previewed (a reference that says
    False is asked at the nominal gait's times only).
    """

    depends_on_time: ClassVar[bool] = True

    @abstractmethod
    def foothold(self, index: int, touchdown_time: float) -> DesiredFoothold:
        """Return the desired foothold of stance ``index`` touching down at ``touchdown_time``."""


class FootholdList(FootholdReference):
    """Footholds given in advance (stepping stones); after the last, run on the last two."""

    depends_on_time: ClassVar[bool] = False

    def __init__(self, footsteps: tuple[Footstep, ...]) -> None:
        if len(footsteps) < 2:
            raise InvalidInputError("a running foothold list needs at least two footholds")
        self.footsteps = footsteps

    def foothold(self, index: int, touchdown_time: float) -> DesiredFoothold:
        """Return footstep ``index``."""
        n = len(self.footsteps)
        k = index if index < n else n - 2 + (index - n) % 2
        f = self.footsteps[k]
        return DesiredFoothold(f.position.copy(), f.yaw, f.side)


class Joystick(FootholdReference):
    """A speed and yaw-rate command; footholds beside the commanded path.

    Parameters
    ----------
    times
        Knots [s] of the piecewise-linear profiles, increasing.
    speeds
        Forward speed at the knots [m/s].
    yaw_rates
        Turning rate at the knots [rad/s].
    lateral_offset
        Distance of each foothold from the path [m] (half the step width).
    start
        Path pose (x [m], y [m], heading [rad]) at the first knot time; the path is held
        there before it.
    first_side
        Foot of stance 0.
    terrain
        Ground for the foothold heights.
    """

    def __init__(
        self,
        times: npt.ArrayLike,
        speeds: npt.ArrayLike,
        yaw_rates: npt.ArrayLike | None = None,
        lateral_offset: float = 0.1,
        start: tuple[float, float, float] = (0.0, 0.0, 0.0),
        first_side: Side = Side.LEFT,
        terrain: Terrain | None = None,
        horizon: float = 120.0,  # [s] after the first knot
        resolution: float = 1e-3,
    ) -> None:
        knots = (
            as_increasing_times(times, "times")
            if np.size(times) > 1
            else as_array(times, "times", (1,))
        )
        v = as_array(speeds, "speeds", knots.shape)
        w = np.zeros_like(v) if yaw_rates is None else as_array(yaw_rates, "yaw_rates", knots.shape)
        self.lateral_offset = float(lateral_offset)
        self.first_side = first_side
        self.terrain = terrain or FlatTerrain()
        self._grid = np.arange(float(knots[0]), float(knots[0]) + horizon, resolution)
        self._first, self._last = float(self._grid[0]), float(self._grid[-1])
        self._resolution = float(resolution)
        self._speed = np.interp(self._grid, knots, v)
        yaw_rate = np.interp(self._grid, knots, w)
        heading = start[2] + np.concatenate(([0.0], np.cumsum(yaw_rate[:-1]) * resolution))
        dx = self._speed * np.cos(heading) * resolution
        dy = self._speed * np.sin(heading) * resolution
        self._x = start[0] + np.concatenate(([0.0], np.cumsum(dx[:-1])))
        self._y = start[1] + np.concatenate(([0.0], np.cumsum(dy[:-1])))
        self._heading = heading

    def speed(self, t: float) -> float:
        """Return the commanded speed [m/s] at ``t`` [s]."""
        return self._interpolate(self._speed, t, self._segment(t))

    def pose(self, t: float) -> tuple[float, float, float]:
        """Return the path pose (x [m], y [m], heading [rad]) at ``t`` [s]."""
        j = self._segment(t)
        return (
            self._interpolate(self._x, t, j),
            self._interpolate(self._y, t, j),
            self._interpolate(self._heading, t, j),
        )

    # The profiles are sampled on a uniform grid and read between its samples as np.interp
    # reads them (the same segment, the same formula: the same floats), without its
    # per-call set-up: the BID preview asks for a dozen poses a tick.

    def _segment(self, t: float) -> int:
        """Return j with grid[j] ≤ t < grid[j + 1]; −1 before the grid, its last index after."""
        grid = self._grid
        if not t >= self._first:
            return -1
        if t >= self._last:
            return len(grid) - 1
        j = min(int((t - self._first) / self._resolution), len(grid) - 2)
        while float(grid[j]) > t:
            j -= 1
        while float(grid[j + 1]) <= t:
            j += 1
        return j

    def _interpolate(self, values: FloatArray, t: float, j: int) -> float:
        """Return ``values`` [unit] at ``t`` [s] on the segment j of :meth:`_segment`."""
        if j < 0:
            return float(values[0])
        if j >= len(values) - 1:
            return float(values[-1])
        x0 = float(self._grid[j])
        y0 = float(values[j])
        if x0 == t:
            return y0
        slope = (float(values[j + 1]) - y0) / (float(self._grid[j + 1]) - x0)
        return slope * (t - x0) + y0

    def foothold(self, index: int, touchdown_time: float) -> DesiredFoothold:
        """Return the point beside the path at the touch-down time."""
        side = self.first_side if index % 2 == 0 else self.first_side.other
        x, y, heading = self.pose(touchdown_time)
        offset = self.lateral_offset * side.lateral_sign
        fx, fy = x - offset * math.sin(heading), y + offset * math.cos(heading)
        return DesiredFoothold(np.array([fx, fy, self.terrain.height_at(fx, fy)]), heading, side)
