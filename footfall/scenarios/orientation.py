"""Orientation tracking on SO(3): the chapter-3 toolbox in one closed loop.

A free rigid body (think of a torso) must follow a quaternion spline through waypoints
(Sec. 3.4.2) from a start 170° away from the plan. The tracking law (3.31)–(3.38) gives
ζ̈_des, mapped to a world-frame ω̇_des by (3.42); velocity-limit attractors (3.10)–(3.13)
cap the angular speed per world axis; the body integrates ω̇ exactly on SO(3) at 1 kHz.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from footfall._checks import as_positive_duration
from footfall._typing import FloatArray
from footfall.math import (
    AttractorPoles,
    MotionLimits,
    QuaternionGains,
    QuaternionSpline,
    acceleration_bounds,
    angular_acceleration_command,
    angular_velocity,
    feasible_acceleration,
    from_axis_angle,
    from_rotation_vector,
    multiply,
    rotation_angle,
)


def _default_waypoints() -> tuple[tuple[float, ...], ...]:
    axes_angles = [
        ((0.0, 0.0, 1.0), 0.0),
        ((0.0, 0.0, 1.0), 1.2),
        ((1.0, 0.0, 0.0), 0.6),
        ((0.0, 1.0, 0.2), -0.9),
        ((0.0, 0.0, 1.0), -0.4),
    ]
    return tuple(tuple(from_axis_angle(a, angle)) for a, angle in axes_angles)


@dataclass(frozen=True)
class OrientationScenario:
    """Parameters of the orientation tracking experiment.

    Attributes
    ----------
    waypoint_times
        Spline waypoint times [s].
    waypoints
        Unit quaternions [η, ε], one per time.
    initial_error_deg
        Angle between the start and the first waypoint [deg].
    poles
        Closed-loop poles of the tracking law [1/s].
    max_angular_speed
        Speed limit per world axis [rad/s], enforced by constraint attractors.
    duration
        Simulated time [s].
    dt
        Control and integration step [s].
    """

    waypoint_times: tuple[float, ...] = (0.0, 1.5, 3.0, 4.5, 6.0)
    waypoints: tuple[tuple[float, ...], ...] = field(default_factory=_default_waypoints)
    initial_error_deg: float = 170.0
    poles: tuple[float, float] = (-5.0, -5.0)
    max_angular_speed: float = 4.0
    duration: float = 8.0
    dt: float = 1e-3


@dataclass(frozen=True)
class OrientationTrackingResult:
    """Log and metrics of one run.

    Attributes
    ----------
    time
        Sample times [s], shape (k,).
    error_rad
        Rotation angle between body and reference [rad], shape (k,).
    omega
        Body angular velocity in the world frame [rad/s], shape (k, 3).
    omega_ref
        Reference angular velocity in the world frame [rad/s], shape (k, 3).
    zeta, zeta_ref
        Body and reference quaternions, shape (k, 4), the reference sign-aligned to ζ.
    metrics
        Scalar results, JSON-ready; None where a quantity is undefined (never settled).
    """

    time: FloatArray
    error_rad: FloatArray
    omega: FloatArray
    omega_ref: FloatArray
    zeta: FloatArray
    zeta_ref: FloatArray
    metrics: dict[str, float | None]


def run_orientation_tracking(
    scenario: OrientationScenario | None = None,
) -> OrientationTrackingResult:
    """Simulate the scenario and return its log and metrics."""
    scenario = scenario or OrientationScenario()
    dt = as_positive_duration(scenario.dt, "dt")
    steps = round(as_positive_duration(scenario.duration, "duration") / dt)
    spline = QuaternionSpline(scenario.waypoint_times, scenario.waypoints)
    gains = QuaternionGains.from_poles(*scenario.poles)
    speed = scenario.max_angular_speed
    limits = MotionLimits.symmetric_velocity([-np.inf] * 3, [np.inf] * 3, [speed] * 3)
    offset = from_axis_angle([1.0, 1.0, 0.0], np.deg2rad(scenario.initial_error_deg))
    zeta = multiply(offset, spline.evaluate(0.0).zeta)
    omega = np.zeros(3)

    time = dt * np.arange(steps + 1, dtype=np.float64)
    log_zeta, log_ref, log_omega, log_omega_ref = [], [], [], []
    for k in range(steps + 1):
        reference = spline.evaluate(time[k])
        sign = 1.0 if reference.zeta @ zeta >= 0.0 else -1.0
        log_zeta.append(zeta)
        log_ref.append(sign * reference.zeta)
        log_omega.append(omega)
        log_omega_ref.append(angular_velocity(reference.zeta, reference.zeta_dot))
        omega_dot_des = angular_acceleration_command(zeta, omega, reference, gains)
        bounds = acceleration_bounds(np.zeros(3), omega, limits, AttractorPoles())
        omega = omega + dt * feasible_acceleration(omega_dot_des, bounds)
        zeta = multiply(from_rotation_vector(dt * omega), zeta)  # Ṙ = [ω×] R, exact

    zetas, refs = np.array(log_zeta), np.array(log_ref)
    errors = np.array([rotation_angle(a, b) for a, b in zip(zetas, refs, strict=True)])
    omegas = np.array(log_omega)
    # Settled from the first sample after the last one more than 1° off (None: never).
    above = np.nonzero(errors > np.deg2rad(1.0))[0]
    first_settled = int(above[-1]) + 1 if above.size else 0
    settled = first_settled <= steps
    metrics: dict[str, float | None] = {
        "duration_s": float(time[-1]),
        "initial_error_deg": float(np.rad2deg(errors[0])),
        "final_error_deg": float(np.rad2deg(errors[-1])),
        "settling_time_1deg_s": float(time[first_settled]) if settled else None,
        "tracking_error_rms_after_settling_deg": (
            float(np.rad2deg(np.sqrt(np.mean(errors[first_settled:] ** 2)))) if settled else None
        ),
        "max_angular_speed_per_axis_rad_s": float(np.abs(omegas).max()),
        "angular_speed_limit_rad_s": speed,
    }
    return OrientationTrackingResult(
        time, errors, omegas, np.array(log_omega_ref), zetas, refs, metrics
    )
