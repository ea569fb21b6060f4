from collections.abc import Callable

import numpy as np
import pytest

from footfall.errors import InvalidGainError, NotUnitQuaternionError
from footfall.math import (
    QuaternionGains,
    QuaternionPoint,
    QuaternionSpline,
    angular_acceleration_command,
    angular_velocity,
    from_axis_angle,
    from_rotation_vector,
    multiply,
    rotation_angle,
    to_rotation_matrix,
)

GAINS = QuaternionGains.from_poles(-6.0, -6.0)
DT = 1e-3


def simulate(
    zeta: np.ndarray,
    reference: Callable[[float], QuaternionPoint],
    duration: float,
    gains: QuaternionGains = GAINS,
) -> tuple[np.ndarray, np.ndarray, list[QuaternionPoint]]:
    """Rigid body on SO(3) with commanded world-frame ω̇; exact exponential update of ζ."""
    omega = np.zeros(3)
    errors, omega_errors, refs = [], [], []
    for k in range(int(duration / DT)):
        ref = reference(k * DT)
        omega_dot = angular_acceleration_command(zeta, omega, ref, gains)
        omega = omega + DT * omega_dot
        zeta = multiply(from_rotation_vector(DT * omega), zeta)  # Ṙ = [ω×] R
        ref_next = reference((k + 1) * DT)
        errors.append(rotation_angle(zeta, ref_next.zeta))
        omega_errors.append(np.linalg.norm(omega - angular_velocity(*ref_next[:2])))
        refs.append(ref_next)
    return np.array(errors), np.array(omega_errors), refs


@pytest.mark.parametrize("angle_deg", [10.0, 90.0, 150.0, 170.0])
@pytest.mark.parametrize("flip", [1.0, -1.0])
def test_regulation_converges_from_large_errors(angle_deg: float, flip: float) -> None:
    target = from_axis_angle([0.2, 1.0, -0.4], 0.7)
    start = multiply(target, from_axis_angle([1.0, -0.3, 0.5], np.deg2rad(angle_deg)))
    fixed = QuaternionPoint(flip * target, np.zeros(4), np.zeros(4))
    errors, omega_errors, _ = simulate(start, lambda t: fixed, 4.0)
    assert abs(errors[0] - np.deg2rad(angle_deg)) < 0.01
    assert errors[-1] < 1e-4
    assert omega_errors[-1] < 1e-3
    # Critically damped poles: the error never grows by more than a sampling step.
    assert np.all(np.diff(errors) < 1e-9)


def test_tracking_converges_to_a_moving_spline_reference_from_170_degrees() -> None:
    waypoints = [
        from_axis_angle([0.0, 0.0, 1.0], 0.0),
        from_axis_angle([0.0, 1.0, 1.0], 1.2),
        from_axis_angle([1.0, 0.0, 0.3], -1.5),
        from_axis_angle([0.3, -1.0, 0.0], 2.5),
    ]
    spline = QuaternionSpline([0.0, 2.0, 4.0, 6.0], waypoints)
    start = multiply(from_axis_angle([1.0, 1.0, 0.0], np.deg2rad(170.0)), waypoints[0])
    errors, omega_errors, refs = simulate(start, spline.evaluate, 6.0)
    assert errors[0] > np.deg2rad(165.0)
    settled = slice(int(2.5 / DT), None)  # the reference still moves fast here
    assert errors[settled].max() < 2e-3
    assert omega_errors[settled].max() < 1e-2
    moving = max(np.linalg.norm(angular_velocity(*r[:2])) for r in refs[settled])
    assert moving > 0.5  # [rad/s]: tracking, not regulation


def test_small_errors_decay_at_the_placed_poles() -> None:
    target = from_axis_angle([0.0, 0.0, 1.0], 0.3)
    start = multiply(target, from_axis_angle([1.0, 0.0, 0.0], 1e-3))
    fixed = QuaternionPoint(target, np.zeros(4), np.zeros(4))
    gains = QuaternionGains.from_poles(-3.0, -12.0)
    errors, _, _ = simulate(start, lambda t: fixed, 2.0, gains)
    # Late in the transient the slow pole −3 [1/s] dominates: log-error slope −3.
    t1, t2 = int(1.0 / DT), int(1.8 / DT)
    rate = np.log(errors[t2] / errors[t1]) / ((t2 - t1) * DT)
    assert abs(rate + 3.0) < 0.03


def test_world_frame_omega_integration_rotates_the_matrix_as_expected() -> None:
    zeta = from_axis_angle([0.3, 0.1, 1.0], 0.8)
    omega = np.array([0.0, 0.0, 1.0])
    after = multiply(from_rotation_vector(0.5 * omega), zeta)
    R_z = to_rotation_matrix(from_axis_angle([0.0, 0.0, 1.0], 0.5))
    np.testing.assert_allclose(to_rotation_matrix(after), R_z @ to_rotation_matrix(zeta))


def test_bad_gains_and_states_raise_named_errors() -> None:
    with pytest.raises(InvalidGainError, match="stiffness"):
        QuaternionGains(stiffness=0.0, damping=1.0)
    with pytest.raises(InvalidGainError, match="damping"):
        QuaternionGains(stiffness=1.0, damping=-1.0)
    with pytest.raises(InvalidGainError, match="negative"):
        QuaternionGains.from_poles(-1.0, 1.0)
    with pytest.raises(InvalidGainError, match="real"):
        QuaternionGains.from_poles(-2 + 1j, -2 - 1j)  # type: ignore[arg-type]
    ref = QuaternionPoint(np.array([1.0, 0, 0, 0]), np.zeros(4), np.zeros(4))
    with pytest.raises(NotUnitQuaternionError):
        angular_acceleration_command([0.5, 0, 0, 0], np.zeros(3), ref, GAINS)
