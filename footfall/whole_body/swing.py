"""Swing-foot trajectories (thesis (4.14)–(4.17)).

Horizontally a quintic from the lift-off position to the target, vertically a sextic whose
seventh condition lifts the foot to a clearance above the higher of both ends at mid-swing
(4.14); both with zero velocity and acceleration at lift-off and touchdown and evaluated by
(4.15). The sole's orientation follows a quaternion polynomial of the same kind from the
lift-off to the target yaw (Sec. 3.4.2), tracked by (3.34)/(3.38) and (4.17) in the
whole-body controller.

On terrain, the apex is raised to the least height whose sole clears the ground along
the way, and the horizontal motion may start later and end earlier (the foot rises first
and comes down last) where that lowers it: the thesis's profile cuts stair edges.

Step adjustment moves the target during swing; :meth:`SwingTrajectory.retarget` then
re-plans from the reference's current position, velocity and acceleration, so the
reference stays C2, to the new target at the same touchdown time, keeping the vertical
profile's shape (lifted by what the target rose). A re-plan does not re-check the terrain.

A re-plan may also be bounded in its horizontal acceleration. Late in a swing a small move
of the target asks a lot of the leg: the quintic's part that carries the move Δ over the
remaining time T peaks at (10/√3) |Δ|/T², 24 m/s² for 6 cm in the last 0.12 s. The leg's
reaction then reaches the CoM, whose error step adjustment answers by moving the target
further (README, "Pushes at every phase"). With a bound, the target moves only as far
towards the new one as the bound allows: the foot lands where the leg can take it, and
the next step absorbs the rest.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array, as_positive_duration, as_scalar
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.footsteps import FlatTerrain, Terrain
from footfall.math import (
    Polynomial,
    QuaternionPoint,
    QuaternionSpline,
    from_axis_angle,
)
from footfall.wbc import FrameReference

HORIZONTAL_DELAYS = (0.0, 0.1, 0.2, 0.3)
"""Shares of the swing time by which the horizontal motion may start late and end early;
on terrain, the one that needs the lowest apex is taken (the earliest among equals)."""

MAX_EXTRA_APEX = 0.25
"""Largest raise of the mid-swing point above the nominal clearance [m]."""

CLEARANCE_SAMPLES = 1001
"""Instants at which a planned swing is checked against the terrain."""

GROUND_TOLERANCE = 1e-3
"""How far a sole corner may dip below the terrain between samples [m]."""

FROZEN_BEFORE_TOUCHDOWN = 0.04
"""Targets are not moved in the last 40 ms of the horizontal motion [s]: the re-planned
polynomial would need accelerations far beyond what the leg can give."""

ACCELERATION_SAMPLES = 21
"""Instants of the rest of a swing at which a bounded re-plan's acceleration is checked."""

MID_SWING_MARGIN = 0.02
"""A re-plan keeps a mid-way height condition only if it lies this far ahead [s]."""


def yaw_quaternion(yaw: float) -> FloatArray:
    """Return the unit quaternion [η, ε] of a rotation by ``yaw`` [rad] about world z."""
    return from_axis_angle(np.array([0.0, 0.0, 1.0]), yaw)


def heading(rotation: FloatArray) -> float:
    """Return the yaw [rad] of a rotation matrix: the angle of its x axis about world z."""
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


@dataclass(frozen=True)
class SwingReference(FrameReference):
    """The sole's reference at one instant: a frame task's reference with every part set.

    Position [m], velocity [m/s] and acceleration [m/s²] of the sole origin (world), and
    the sole's orientation with its rates.
    """

    position: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    orientation: QuaternionPoint


@dataclass(frozen=True)
class SwingTrajectory:
    """One swing from lift-off to touchdown.

    Build with :meth:`plan`. Before lift-off and after touchdown the reference rests at the
    end points.

    Attributes
    ----------
    start_time, end_time
        Lift-off and touchdown [s].
    horizontal_start, horizontal_end
        When the horizontal motion starts and ends [s]: the swing's ends, or later and
        earlier where the foot must rise before it moves (a stair tread in the way).
    target
        Touchdown position of the sole origin [m].
    clearance
        Height of the mid-swing point above the higher end [m].
    apex_height
        Height of the mid-swing point [m] (world z).
    horizontal
        x, y polynomial (4.14), 5th order, on [horizontal_start, horizontal_end].
    vertical
        z polynomial (4.14), 6th order with the mid-swing condition.
    orientation
        Quaternion spline through two waypoints, from the lift-off to the touchdown yaw.
    touchdown_speed
        Downward speed [m/s] of the sole at touchdown; after it, the reference goes on down
        at this speed until the foot meets the ground (0: it rests at the target).

    Raises
    ------
    InvalidInputError
        An orientation spline through more than two waypoints.
    """

    start_time: float
    end_time: float
    horizontal_start: float
    horizontal_end: float
    target: FloatArray
    clearance: float
    apex_height: float
    horizontal: Polynomial
    vertical: Polynomial
    orientation: QuaternionSpline
    touchdown_speed: float = 0.0
    _curve: _core.SwingCurve = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # Evaluated every tick (reference): the plan handed to the core once.
        h, v, spline = self.horizontal, self.vertical, self.orientation
        if spline.times.size != 2:  # the core blends two waypoints (5.34)-(5.36)
            raise InvalidInputError(
                f"a swing's orientation spline has two waypoints, not {spline.times.size}"
            )
        curve = _core.SwingCurve(
            h.coefficients,
            h.time_offset,
            h.time_scale,
            v.coefficients.reshape(-1, 1),
            v.time_offset,
            v.time_scale,
            np.array([self.start_time, self.end_time, self.horizontal_start, self.horizontal_end]),
            spline.times,
            spline.waypoints,
            self.touchdown_speed,
        )
        object.__setattr__(self, "_curve", curve)

    @classmethod
    def plan(
        cls,
        start: npt.ArrayLike,
        start_yaw: float,
        target: npt.ArrayLike,
        target_yaw: float,
        start_time: float,
        duration: float,
        clearance: float,
        terrain: Terrain | None = None,
        sole_corners: npt.ArrayLike | None = None,
        touchdown_speed: float = 0.0,
    ) -> SwingTrajectory:
        """Return the swing from ``start`` to ``target`` [m] over ``duration`` [s] (4.14).

        The mid-swing point is ``clearance`` [m] above the higher end. The sole arrives at
        rest, or coming down at ``touchdown_speed`` [m/s] (a runner's foot, which should
        meet the ground when the CoM does, not hover above it). With a ``terrain``
        and the sole's ``sole_corners`` (sole frame, shape (k, 3)), it is raised to the
        least height at which no corner, turned by the lift-off or the touchdown yaw, is
        below the ground under it at any of ``CLEARANCE_SAMPLES`` instants: a 6th-order
        profile with the apex only at mid-swing cuts a stair edge that a sole overhangs
        early (step up) or late (step down) in the swing. The horizontal motion may also
        start later and end earlier by a share of ``HORIZONTAL_DELAYS`` (the foot rises
        before it moves and comes down after), where that asks for a lower apex: over a
        tread higher than both ends, or near a riser.

        Raises
        ------
        InvalidInputError
            Negative clearance, or no apex within ``MAX_EXTRA_APEX`` clears the terrain.
        """
        begin = as_array(start, "start", (3,))
        end = as_array(target, "target", (3,))
        t0 = as_scalar(start_time, "start_time")
        t1 = t0 + as_positive_duration(duration, "duration")
        if not as_scalar(clearance, "clearance") >= 0.0:
            raise InvalidInputError(f"clearance must be >= 0, got {clearance}")
        if not as_scalar(touchdown_speed, "touchdown_speed") >= 0.0:
            raise InvalidInputError(f"touchdown_speed must be >= 0, got {touchdown_speed}")
        v_td = float(touchdown_speed)
        orientation = QuaternionSpline(
            [t0, t1], [yaw_quaternion(start_yaw), yaw_quaternion(target_yaw)]
        )
        nominal = max(begin[2], end[2]) + clearance
        middle = 0.5 * (t0 + t1)
        # On flat ground the sextic stays above equal ends (its apex term is ≥ 0; a sole sunk
        # by a millimetre into the floor changes that by a fraction of one): no check.
        if terrain is None or sole_corners is None or isinstance(terrain, FlatTerrain):
            horizontal = _horizontal(t0, (begin[:2], np.zeros(2), np.zeros(2)), t1, end[:2])
            vertical = _vertical(t0, (begin[2], 0.0, 0.0), t1, end[2], middle, nominal, v_td)
            return cls(
                t0, t1, t0, t1, end, clearance, nominal, horizontal, vertical, orientation, v_td
            )
        # z(t) is affine in the apex height h: z = z₀(t) + h B(t) with B ≥ 0 the polynomial
        # of the mid-swing condition alone; the least h keeping the sole above the ground
        # g(t) at every sample is max (g − z₀)/B where B > 0.
        times = np.linspace(t0, t1, CLEARANCE_SAMPLES)
        base = _vertical(t0, (begin[2], 0.0, 0.0), t1, end[2], middle, 0.0, v_td)
        lift = _vertical(t0, (0.0, 0.0, 0.0), t1, 0.0, middle, 1.0)
        z0, b = base.evaluate(times), lift.evaluate(times)
        inside = b > 1e-3  # not at the ends, where the sole stands on the ground
        best: tuple[float, float, float, Polynomial] | None = None
        for delay in HORIZONTAL_DELAYS:
            h0, h1 = t0 + delay * (t1 - t0), t1 - delay * (t1 - t0)
            horizontal = _horizontal(h0, (begin[:2], np.zeros(2), np.zeros(2)), h1, end[:2])
            xy = horizontal.evaluate(np.clip(times, h0, h1))
            ground = _ground_under_sole(xy, (start_yaw, target_yaw), sole_corners, terrain)
            # A sole standing on the ground may sink into it a little (soft contact): the
            # swing may be as deep below the ground as its ends are.
            sunk = max(0.0, ground[0] - z0[0], ground[-1] - z0[-1])
            lowest = ground[inside] - GROUND_TOLERANCE - sunk
            apex = max(nominal, float(np.max((lowest - z0[inside]) / b[inside])))
            if best is None or apex < best[0] - 1e-3:  # a later start only for a lower apex
                best = (apex, h0, h1, horizontal)
        assert best is not None
        apex, h0, h1, horizontal = best
        if apex <= nominal + MAX_EXTRA_APEX:
            vertical = _vertical(t0, (begin[2], 0.0, 0.0), t1, end[2], middle, apex, v_td)
            return cls(
                t0, t1, h0, h1, end, clearance, apex, horizontal, vertical, orientation, v_td
            )
        raise InvalidInputError(
            f"no swing from {begin} to {end} clears the terrain with an apex up to "
            f"{MAX_EXTRA_APEX} m above the nominal {nominal:.3f} m"
        )

    def is_frozen(self, t: float) -> bool:
        """Return whether the target can no longer move at time ``t`` [s] (see retarget)."""
        return t >= self.horizontal_end - FROZEN_BEFORE_TOUCHDOWN

    def retarget(
        self,
        t: float,
        target: npt.ArrayLike,
        end_time: float | None = None,
        max_acceleration: float = math.inf,
    ) -> SwingTrajectory:
        """Return the swing re-planned at time ``t`` [s] to a new ``target`` [m].

        The new reference continues the current one's position, velocity and acceleration
        at ``t`` and touches down at ``end_time`` [s] (default: the same time; a runner's
        previewed touch-down moves with its state), its horizontal motion ending as much
        earlier as it did; in the last ``FROZEN_BEFORE_TOUCHDOWN`` seconds of the
        horizontal motion, and outside the swing, the trajectory is kept.

        ``max_acceleration`` [m/s²] bounds the horizontal acceleration of the re-plan, or
        the peak of the re-plan to the old target where that is higher (the swing needs it
        anyway): a target beyond the bound is approached part-way along the line from the
        old one, and the returned swing's ``target`` is where the foot will land.
        """
        time = as_scalar(t, "t")
        end = as_array(target, "target", (3,))
        if time <= self.start_time or self.is_frozen(time):
            return self
        t1 = self.end_time if end_time is None else as_scalar(end_time, "end_time")
        h1 = self.horizontal_end + (t1 - self.end_time)
        if h1 - FROZEN_BEFORE_TOUCHDOWN <= time:  # too late to end earlier: keep the end
            t1, h1 = self.end_time, self.horizontal_end
        h0 = max(time, self.horizontal_start)
        now = self.reference(h0)
        start = (now.position[:2], now.velocity[:2], now.acceleration[:2])
        horizontal = _horizontal(h0, start, h1, end[:2])
        share = _reachable_share(horizontal, h0, h1, end - self.target, max_acceleration)
        if share < 1.0:
            end = self.target + share * (end - self.target)
            horizontal = _horizontal(h0, start, h1, end[:2])
        now_z = self.vertical.sample_rows(time)[:, 0].tolist()  # z, ż, z̈
        # The vertical profile keeps its shape, lifted by what the target rose: its point
        # halfway through the remaining swing (always well inside, so the sextic stays
        # tame) moves up by max(0, Δz) and the end to the new height.
        rise = max(0.0, float(end[2] - self.target[2]))
        middle = 0.5 * (time + t1)
        lifted = float(self.vertical.evaluate(min(middle, self.end_time))) + rise
        vertical = _vertical(
            time,
            now_z,
            t1,
            end[2],
            middle if t1 - time > 2 * MID_SWING_MARGIN else None,
            lifted,
            self.touchdown_speed,
        )
        apex = self.apex_height + rise
        return SwingTrajectory(
            self.start_time,
            t1,
            h0,
            h1,
            end,
            self.clearance,
            apex,
            horizontal,
            vertical,
            self.orientation,
            self.touchdown_speed,
        )

    def reference(self, t: float) -> SwingReference:
        """Return the sole reference at time ``t`` [s] (4.15), evaluated by the core."""
        linear, orientation = self._curve.evaluate(as_scalar(t, "t"))
        return SwingReference(linear[0], linear[1], linear[2], QuaternionPoint(*orientation))


_QUINTIC_DERIVATIVES = np.array([0, 1, 2, 0, 1, 2])
"""Derivative orders of a quintic's conditions: the value and its rates at both ends."""

_SEXTIC_DERIVATIVES = np.array([0, 1, 2, 0, 0, 1, 2])
"""The same with a mid-way value: the vertical sextic's through its apex."""


def _horizontal(t0: float, start: Sequence[FloatArray], t1: float, end: FloatArray) -> Polynomial:
    """Return the x, y polynomial of (4.14) from ``start`` (p, ṗ, p̈) at t0 to rest at t1."""
    values = np.zeros((6, 2))
    values[0], values[1], values[2], values[3] = start[0], start[1], start[2], end
    times = np.array([t0, t0, t0, t1, t1, t1], dtype=np.float64)
    return Polynomial.through(times, _QUINTIC_DERIVATIVES, values)


def _reachable_share(
    horizontal: Polynomial, t0: float, t1: float, move: FloatArray, max_acceleration: float
) -> float:
    """Return the largest share s ∈ [0, 1] of a target's ``move`` [m] within the bound.

    ``horizontal`` is the re-plan on [t0, t1] to the moved target. The re-plans to the old
    target and to the moved one share their start conditions, so their difference is the
    rest-to-rest quintic of the move: acceleration a(τ) = a_kept(τ) + s g(τ) Δ with
    g(τ) = (60τ − 180τ² + 120τ³)/T², τ = (t − t0)/T, T = t1 − t0. At each sample,
    |a_kept + s g Δ| ≤ a_max is a quadratic in s; the bound a_max is ``max_acceleration``
    or the kept re-plan's own peak, whichever is higher.
    """
    if not math.isfinite(max_acceleration):
        return 1.0
    tau = np.linspace(0.0, 1.0, ACCELERATION_SAMPLES)
    duration = t1 - t0
    acceleration = horizontal.evaluate(t0 + duration * tau, 2)
    if float(np.max(np.einsum("ij,ij->i", acceleration, acceleration))) <= max_acceleration**2:
        return 1.0
    shape = (60.0 * tau - 180.0 * tau**2 + 120.0 * tau**3) / duration**2
    change = shape[:, None] * move[:2]  # g(τ) Δ
    kept = acceleration - change
    bound = max(max_acceleration, float(np.max(np.linalg.norm(kept, axis=1))))
    q = np.einsum("ij,ij->i", change, change)
    p = np.einsum("ij,ij->i", kept, change)
    c = np.einsum("ij,ij->i", kept, kept) - bound**2  # ≤ 0: the kept re-plan is within
    moving = q > 1e-12
    roots = (-p[moving] + np.sqrt(p[moving] ** 2 - q[moving] * c[moving])) / q[moving]
    return float(min(1.0, np.min(roots, initial=1.0)))


def _ground_under_sole(
    xy: FloatArray, yaws: tuple[float, float], sole_corners: npt.ArrayLike, terrain: Terrain
) -> FloatArray:
    """Return the highest ground [m] under the sole corners at each sample of ``xy``."""
    corners = as_array(sole_corners, "sole_corners", (None, 3))
    ground = np.full(xy.shape[0], -np.inf)
    for yaw in yaws:
        c, s = np.cos(yaw), np.sin(yaw)
        x = xy[:, :1] + c * corners[:, 0] - s * corners[:, 1]
        y = xy[:, 1:] + s * corners[:, 0] + c * corners[:, 1]
        ground = np.maximum(ground, terrain.height(x, y).max(axis=1))
    return ground


def _vertical(
    t0: float,
    start: Sequence[float],
    t1: float,
    end: float,
    middle: float | None,
    apex: float,
    touchdown_speed: float = 0.0,
) -> Polynomial:
    """Return the vertical polynomial z(t) of (4.14).

    From ``start`` = (z, ż, z̈) at t0 to ``end`` at t1, arriving with ż = −``touchdown_speed``
    and z̈ = 0, through ``apex`` at ``middle`` when given.
    """
    if middle is None:
        times = [t0, t0, t0, t1, t1, t1]
        values = [start[0], start[1], start[2], end, -touchdown_speed, 0.0]
        derivatives = _QUINTIC_DERIVATIVES
    else:
        times = [t0, t0, t0, middle, t1, t1, t1]
        values = [start[0], start[1], start[2], apex, end, -touchdown_speed, 0.0]
        derivatives = _SEXTIC_DERIVATIVES
    return Polynomial.through(
        np.array(times, dtype=np.float64), derivatives, np.array(values, dtype=np.float64)
    )
