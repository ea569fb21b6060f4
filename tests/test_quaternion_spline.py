import numpy as np
import pytest

from footfall.errors import (
    DegenerateQuaternionError,
    InvalidDurationError,
    InvalidInputError,
    NotUnitQuaternionError,
    ShapeMismatchError,
)
from footfall.math import (
    QuaternionSpline,
    from_axis_angle,
    multiply,
    project_to_unit_sphere,
    rotation_angle,
    shortest_path_waypoints,
)

TIMES = np.array([0.0, 0.8, 1.5, 2.6, 3.0])


def waypoints_with_flipped_signs() -> np.ndarray:
    rng = np.random.default_rng(5)
    q = from_axis_angle([0.0, 0.0, 1.0], 0.2)
    waypoints = [q]
    for sign in (-1.0, 1.0, -1.0, -1.0):
        q = multiply(q, from_axis_angle(rng.normal(size=3), rng.uniform(0.3, 1.2)))
        waypoints.append(sign * q)
    return np.array(waypoints)


SPLINE = QuaternionSpline(TIMES, waypoints_with_flipped_signs())
GRID = np.linspace(-0.2, 3.2, 137)


def test_unit_norm_and_the_differential_constraints_hold_everywhere() -> None:
    for t in GRID:
        zeta, zeta_dot, zeta_ddot = SPLINE.evaluate(t)
        assert abs(zeta @ zeta - 1.0) < 1e-14  # (3.15)
        assert abs(zeta @ zeta_dot) < 1e-13  # (3.27)
        assert abs(zeta @ zeta_ddot + zeta_dot @ zeta_dot) < 1e-12  # (3.29)


def test_waypoints_are_hit() -> None:
    preprocessed = SPLINE.waypoints
    for t, wp in zip(TIMES, preprocessed, strict=True):
        np.testing.assert_allclose(SPLINE.evaluate(t).zeta, wp, atol=1e-12)
    for given, wp in zip(waypoints_with_flipped_signs(), preprocessed, strict=True):
        assert rotation_angle(given, wp) < 1e-7  # the same rotation


def test_velocity_and_acceleration_match_numerical_derivatives() -> None:
    h = 1e-5
    for t in np.linspace(0.05, 2.95, 31):
        before, now, after = SPLINE.evaluate(t - h), SPLINE.evaluate(t), SPLINE.evaluate(t + h)
        np.testing.assert_allclose(now.zeta_dot, (after.zeta - before.zeta) / (2 * h), atol=1e-7)
        np.testing.assert_allclose(
            now.zeta_ddot, (after.zeta_dot - before.zeta_dot) / (2 * h), atol=1e-6
        )


def test_thesis_acceleration_3_30_alone_is_not_the_derivative_of_3_28() -> None:
    # Control experiment for the extra tangential term of project_to_unit_sphere.
    q_nu, qd_nu, qdd_nu = np.array([1.0, 0.2, 0.1, 0.0]), np.array([0.5, 1.0, 0, 0]), np.zeros(4)
    exact = project_to_unit_sphere(q_nu, qd_nu, qdd_nu)
    thesis = -(exact.zeta_dot @ exact.zeta_dot) * exact.zeta  # (3.30) with ζ̈_NU = 0
    h = 1e-6
    numeric = (
        project_to_unit_sphere(q_nu + h * qd_nu, qd_nu, qdd_nu).zeta_dot
        - project_to_unit_sphere(q_nu - h * qd_nu, qd_nu, qdd_nu).zeta_dot
    ) / (2 * h)
    np.testing.assert_allclose(exact.zeta_ddot, numeric, atol=1e-8)
    assert np.linalg.norm(thesis - numeric) > 0.1 * np.linalg.norm(numeric)


def test_trajectory_is_c2_across_waypoints() -> None:
    for t in TIMES[1:-1]:
        before, after = SPLINE.evaluate(t - 1e-9), SPLINE.evaluate(t + 1e-9)
        for a, b in zip(before, after, strict=True):
            np.testing.assert_allclose(a, b, atol=1e-6)


def test_starts_and_ends_at_rest_and_holds_outside() -> None:
    for t in (TIMES[0], TIMES[-1], TIMES[0] - 1.0, TIMES[-1] + 1.0):
        point = SPLINE.evaluate(t)
        np.testing.assert_allclose(point.zeta_dot, 0.0, atol=1e-12)
        np.testing.assert_allclose(point.zeta_ddot, 0.0, atol=1e-10)
    np.testing.assert_allclose(SPLINE.evaluate(-5.0).zeta, SPLINE.waypoints[0])
    np.testing.assert_allclose(SPLINE.evaluate(9.0).zeta, SPLINE.waypoints[-1])


def test_shortest_path_is_taken_when_a_waypoint_is_given_as_its_far_antipode() -> None:
    start = from_axis_angle([0.0, 0.0, 1.0], 0.0)
    goal = -from_axis_angle([0.0, 0.0, 1.0], np.deg2rad(40.0))  # far antipode of +40°
    spline = QuaternionSpline([0.0, 1.0], [start, goal])
    angles = [rotation_angle(spline.evaluate(t).zeta, start) for t in np.linspace(0, 1, 101)]
    assert max(angles) <= np.deg2rad(40.0) + 1e-9
    assert np.all(np.diff(angles) >= -1e-12)  # monotone from start to goal
    np.testing.assert_allclose(shortest_path_waypoints([start, goal])[1], -goal)


def test_bad_input_raises_named_errors() -> None:
    q = np.array([1.0, 0.0, 0.0, 0.0])
    with pytest.raises(InvalidDurationError, match="strictly increasing"):
        QuaternionSpline([0.0, 0.0], [q, q])
    with pytest.raises(ShapeMismatchError, match="3 times but 2"):
        QuaternionSpline([0.0, 1.0, 2.0], [q, q])
    with pytest.raises(InvalidInputError, match="two waypoints"):
        QuaternionSpline([0.0], [q])
    with pytest.raises(NotUnitQuaternionError, match=r"waypoints\[1\]"):
        QuaternionSpline([0.0, 1.0], [q, 2 * q])
    with pytest.raises(DegenerateQuaternionError):
        project_to_unit_sphere(np.zeros(4), np.zeros(4), np.zeros(4))
    with pytest.raises(InvalidInputError):
        SPLINE.evaluate(np.nan)


def test_two_waypoints_take_the_quintic_blend_which_equals_the_spline() -> None:
    from scipy.interpolate import make_interp_spline

    from footfall.math import project_to_unit_sphere

    rng = np.random.default_rng(11)
    a, b = (q / np.linalg.norm(q) for q in rng.normal(size=(2, 4)))
    b = b if a @ b >= 0 else -b
    spline = QuaternionSpline([0.3, 1.1], [a, b])
    rest = [(1, np.zeros(4)), (2, np.zeros(4))]
    general = make_interp_spline([0.3, 1.1], np.array([a, b]), k=5, bc_type=(rest, rest), axis=0)
    for t in np.linspace(0.3, 1.1, 9):
        expected = project_to_unit_sphere(general(t), general(t, nu=1), general(t, nu=2))
        got = spline.evaluate(t)
        for g, e in zip(got, expected, strict=True):
            np.testing.assert_allclose(g, e, atol=1e-12)
