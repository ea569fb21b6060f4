"""Smooth quaternion trajectories through waypoints (thesis Sec. 3.4.2).

Three steps:

1. antipode preprocessing (3.25): each waypoint is replaced by its antipode −ζ (the same
   rotation) when that is closer to the previous one, so every segment takes the short way;
2. Euclidean interpolation of the four components: a quintic spline (C4, hence C2) through
   all waypoints without intermediate stops, at rest (zero velocity and acceleration) at
   both ends — "any interpolation method (such as B-splines)" the thesis allows;
3. consistent projection onto the unit sphere, (3.26), (3.28) and the acceleration of
   :func:`project_to_unit_sphere`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt
from scipy.interpolate import make_interp_spline

from footfall import _core
from footfall._checks import as_array, as_increasing_times, as_scalar
from footfall._typing import FloatArray
from footfall.errors import DegenerateQuaternionError, InvalidInputError, ShapeMismatchError
from footfall.math.quaternion import as_quaternion

# Below this norm the direction of a non-unit quaternion, and so the projection, is lost
# (1e-3; the core's bound, which the swing references use too).
_MIN_NORM: float = _core.MIN_PROJECTION_NORM


class QuaternionPoint(NamedTuple):
    """A unit quaternion with its first two time derivatives.

    Attributes
    ----------
    zeta
        ζ, shape (4,), ζᵀζ = 1 (3.15).
    zeta_dot
        ζ̇ [1/s], ζᵀζ̇ = 0 (3.27).
    zeta_ddot
        ζ̈ [1/s²], ζᵀζ̈ = −ζ̇ᵀζ̇ (3.29).
    """

    zeta: FloatArray
    zeta_dot: FloatArray
    zeta_ddot: FloatArray

    def checked(self, name: str = "reference") -> QuaternionPoint:
        """Return the point as float arrays, ζ of unit norm and all finite.

        Raises
        ------
        ShapeMismatchError, NonFiniteValueError, NotUnitQuaternionError
            Not three finite quaternions, or ζ not of unit norm.
        """
        return QuaternionPoint(
            as_quaternion(self.zeta, f"{name}.zeta"),
            as_quaternion(self.zeta_dot, f"{name}.zeta_dot", unit=False),
            as_quaternion(self.zeta_ddot, f"{name}.zeta_ddot", unit=False),
        )


def shortest_path_waypoints(waypoints: npt.ArrayLike) -> FloatArray:
    """Return the waypoints with each flipped to the antipode closer to its predecessor.

    Implements (3.25), iterated forward from ζ_wp,1 = ζ_wp,des,1.

    Parameters
    ----------
    waypoints
        ζ_wp,des,i, shape (N, 4), unit quaternions.
    """
    wp = as_array(waypoints, "waypoints", shape=(None, 4)).copy()
    for i, q in enumerate(wp):
        as_quaternion(q, f"waypoints[{i}]")
    for i in range(1, len(wp)):
        if wp[i - 1] @ wp[i] < 0.0:
            wp[i] = -wp[i]
    return wp


def project_to_unit_sphere(
    zeta_nu: npt.ArrayLike, zeta_nu_dot: npt.ArrayLike, zeta_nu_ddot: npt.ArrayLike
) -> QuaternionPoint:
    r"""Project a non-unit quaternion and its derivatives onto the unit sphere, consistently.

    With n = ‖ζ_NU‖ and P = I − ζζᵀ:

    .. math::
        ζ = ζ_{NU} / n                                                  (3.26)

        \dot ζ = P \dot ζ_{NU} / n                                    (3.28)

        \ddot ζ = −\dot ζ^T \dot ζ ζ + P \ddot ζ_{NU} / n − 2 (ζ^T \dot ζ_{NU} / n) \dot ζ

    The first two terms of ζ̈ are (3.30). The last, tangential, term is missing from
    (3.30), which is the exact derivative of (3.28) only when the Euclidean trajectory has no
    radial velocity (ζᵀζ̇_NU = 0). With it, ζ̈ is the exact time derivative of ζ̇, so the
    projected trajectory is consistent in the sense of Sec. 3.4.2; (3.29) holds either way.

    Raises
    ------
    DegenerateQuaternionError
        ‖ζ_NU‖ is too small for its direction to be defined.
    """
    q_nu = as_quaternion(zeta_nu, "zeta_nu", unit=False)
    qd_nu = as_quaternion(zeta_nu_dot, "zeta_nu_dot", unit=False)
    qdd_nu = as_quaternion(zeta_nu_ddot, "zeta_nu_ddot", unit=False)
    return _project(q_nu, qd_nu, qdd_nu)


def _project(q_nu: FloatArray, qd_nu: FloatArray, qdd_nu: FloatArray) -> QuaternionPoint:
    """:func:`project_to_unit_sphere` for checked shape-(4,) arrays, in :mod:`footfall._core`."""
    point = _core.project_to_unit_sphere(q_nu, qd_nu, qdd_nu, _MIN_NORM)
    if point is None:
        raise DegenerateQuaternionError(
            f"non-unit quaternion {q_nu} is too close to zero to project onto the unit sphere"
        )
    return QuaternionPoint(*point)


class QuaternionSpline:
    """A C2 unit-quaternion trajectory through N ≥ 2 waypoints, at rest at both ends.

    Before the first and after the last waypoint time the trajectory holds the end
    orientation at rest.

    Parameters
    ----------
    times
        Waypoint times t₁ < ... < t_N [s].
    waypoints
        Unit quaternions, shape (N, 4); either antipode of each may be given.

    Raises
    ------
    InvalidDurationError
        Times not strictly increasing.
    ShapeMismatchError, NotUnitQuaternionError
        Bad waypoints.
    """

    def __init__(self, times: npt.ArrayLike, waypoints: npt.ArrayLike) -> None:
        self._times = as_increasing_times(times, "times")
        if self._times.size < 2:
            raise InvalidInputError("a quaternion spline needs at least two waypoints")
        self._t_start, self._t_end = float(self._times[0]), float(self._times[-1])
        self._waypoints = shortest_path_waypoints(waypoints)
        if self._waypoints.shape[0] != self._times.size:
            raise ShapeMismatchError(
                f"{self._times.size} times but {self._waypoints.shape[0]} waypoints"
            )
        # Through two waypoints the spline is the quintic blend (5.34)-(5.36), evaluated
        # directly: 10 times faster (a torso or swing-foot reference, every tick).
        at_rest = [(1, np.zeros(4)), (2, np.zeros(4))]
        self._euclidean = (
            None
            if self._times.size == 2
            else make_interp_spline(
                self._times, self._waypoints, k=5, bc_type=(at_rest, at_rest), axis=0
            )
        )

    @property
    def times(self) -> FloatArray:
        """Waypoint times [s], shape (N,)."""
        return self._times.copy()

    @property
    def end_time(self) -> float:
        """The last waypoint's time [s], from which the spline rests there."""
        return self._t_end

    @property
    def waypoints(self) -> FloatArray:
        """Waypoints after antipode preprocessing (3.25), shape (N, 4)."""
        return self._waypoints.copy()

    def evaluate(self, t: float) -> QuaternionPoint:
        """Return ζ_ref, ζ̇_ref, ζ̈_ref at time ``t`` [s]."""
        tc = min(max(as_scalar(t, "t"), self._t_start), self._t_end)
        if self._euclidean is None:  # the blend and its projection in one compiled call
            start, end = self._waypoints
            point = _core.quaternion_blend(
                start, end, tc - self._t_start, self._t_end - self._t_start, _MIN_NORM
            )
            if point is None:
                raise DegenerateQuaternionError(
                    f"the blend from {start} to {end} passes too close to zero to project "
                    "onto the unit sphere"
                )
            return QuaternionPoint(*point)
        return _project(self._euclidean(tc), self._euclidean(tc, nu=1), self._euclidean(tc, nu=2))
