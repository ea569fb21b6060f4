"""Where the runner should step: a list of footholds, or a joystick velocity reference."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import ClassVar, NamedTuple

import numpy as np
import numpy.typing as npt

from footfall import _core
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

    def preview_footholds(
        self,
    ) -> Callable[[int, float], DesiredFoothold] | _core.JoystickFootholds:
        """Return what the BID preview asks for footholds: :meth:`foothold`, or compiled ones."""
        return self.foothold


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
        grid = np.arange(float(knots[0]), float(knots[0]) + horizon, resolution)
        speed = np.interp(grid, knots, v)
        yaw_rate = np.interp(grid, knots, w)
        heading = start[2] + np.concatenate(([0.0], np.cumsum(yaw_rate[:-1]) * resolution))
        dx = speed * np.cos(heading) * resolution
        dy = speed * np.sin(heading) * resolution
        x = start[0] + np.concatenate(([0.0], np.cumsum(dx[:-1])))
        y = start[1] + np.concatenate(([0.0], np.cumsum(dy[:-1])))
        # Read between its samples as np.interp reads them, in the core: the BID preview
        # asks for a dozen footholds a tick.
        self._path = _core.JoystickPath(grid, float(resolution), x, y, heading, speed)

    def speed(self, t: float) -> float:
        """Return the commanded speed [m/s] at ``t`` [s]."""
        return self._path.speed(float(t))

    def pose(self, t: float) -> tuple[float, float, float]:
        """Return the path pose (x [m], y [m], heading [rad]) at ``t`` [s]."""
        return self._path.pose(float(t))

    def foothold(self, index: int, touchdown_time: float) -> DesiredFoothold:
        """Return the point beside the path (:meth:`pose`) at the touch-down time."""
        side = self.first_side if index % 2 == 0 else self.first_side.other
        x, y, heading = self.pose(touchdown_time)  # a subclass's path, where it has one
        position, heading = _core.beside_path(
            x, y, heading, self.lateral_offset, side.lateral_sign, 0.0
        )
        position[2] = self.terrain.height_at(position[0], position[1])
        return DesiredFoothold(position, heading, side)

    def preview_footholds(
        self,
    ) -> Callable[[int, float], DesiredFoothold] | _core.JoystickFootholds:
        """Return the footholds compiled on ground of one height, else :meth:`foothold`.

        A subclass that overrides :meth:`foothold` or :meth:`pose` is asked through
        :meth:`foothold`: the compiled footholds lie beside this class's own path.
        """
        height = self.terrain.uniform_height()
        cls = type(self)
        if height is None or cls.foothold is not Joystick.foothold or cls.pose is not Joystick.pose:
            return self.foothold
        sign = self.first_side.lateral_sign
        return _core.JoystickFootholds(self._path, self.lateral_offset, sign, height)
