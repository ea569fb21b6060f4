"""Timing of footfall.math against peer libraries, run side by side in one process.

Prints, for each operation, the median time per call of footfall and of each peer doing
the same job, and the ratio footfall/peer (below 1: footfall is faster). The footfall
functions check their input (shapes, finiteness, unit norm) on every call; the peers'
checks differ, so the ratio includes that cost.

Usage: ``make bench`` (or ``python benchmarks/bench_math.py``).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin
import scipy.interpolate
from scipy.spatial.transform import Rotation, RotationSpline

from footfall.math import (
    AttractorPoles,
    BoundaryCondition,
    MotionLimits,
    Polynomial,
    QuaternionGains,
    QuaternionSpline,
    acceleration_bounds,
    angular_acceleration_command,
    damped_pseudo_inverse,
    feasible_acceleration,
    from_axis_angle,
    from_rotation_matrix,
    to_rotation_matrix,
)


def median_us(call: Callable[[], object], repeats: int = 7, target_s: float = 0.05) -> float:
    """Return the median over ``repeats`` batches of the time per call [µs]."""
    call()
    n = 1
    while True:
        start = time.perf_counter()
        for _ in range(n):
            call()
        if time.perf_counter() - start > target_s / 5 or n > 1_000_000:
            break
        n *= 2
    batches = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(n):
            call()
        batches.append((time.perf_counter() - start) / n * 1e6)
    return statistics.median(batches)


def main() -> None:
    """Run all benchmarks and print the table."""
    rng = np.random.default_rng(0)
    zeta = rng.normal(size=4)
    zeta /= np.linalg.norm(zeta)
    R = to_rotation_matrix(zeta)
    w, x, y, z = zeta

    D = rng.normal(size=(40, 70))
    d = rng.normal(size=40)
    weight, damping = rng.uniform(0.1, 10.0, 40), np.full(70, 1e-4)
    stacked = np.vstack((np.sqrt(weight)[:, None] * D, np.sqrt(damping[0]) * np.eye(70)))
    rhs = np.concatenate((np.sqrt(weight) * d, np.zeros(70)))

    conditions = [
        BoundaryCondition(0.0, 0, 0.1),
        BoundaryCondition(0.0, 1, 0.0),
        BoundaryCondition(0.0, 2, 0.0),
        BoundaryCondition(0.4, 0, 0.3),
        BoundaryCondition(0.4, 1, 0.2),
        BoundaryCondition(0.4, 2, 0.0),
    ]

    times = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    waypoints = np.array([from_axis_angle(rng.normal(size=3), a) for a in (0, 1, 2, 1, 0.5)])
    spline = QuaternionSpline(times, waypoints)
    scipy_spline = RotationSpline(times, Rotation.from_quat(waypoints, scalar_first=True))
    gains = QuaternionGains.from_poles(-10.0, -10.0)
    reference = spline.evaluate(1.3)

    n_joints = 30
    limits = MotionLimits.symmetric_velocity(-np.ones(n_joints), np.ones(n_joints), 5.0)
    q, qd, qdd = rng.uniform(-0.9, 0.9, (3, n_joints))
    poles = AttractorPoles()

    rows: list[tuple[str, Callable[[], object], list[tuple[str, Callable[[], object]]]]] = [
        (
            "quaternion -> rotation matrix (3.21)",
            lambda: to_rotation_matrix(zeta),
            [
                ("scipy Rotation", lambda: Rotation.from_quat(zeta, scalar_first=True).as_matrix()),
                ("pinocchio Quaternion", lambda: pin.Quaternion(w, x, y, z).toRotationMatrix()),
            ],
        ),
        (
            "rotation matrix -> quaternion (3.22-3.23)",
            lambda: from_rotation_matrix(R),
            [
                ("scipy Rotation", lambda: Rotation.from_matrix(R).as_quat(scalar_first=True)),
                ("pinocchio Quaternion", lambda: pin.Quaternion(R).coeffs()),
            ],
        ),
        (
            "damped pseudo-inverse 40x70, solve (3.49)",
            lambda: damped_pseudo_inverse(D, weight, damping) @ d,
            [("numpy lstsq, stacked", lambda: np.linalg.lstsq(stacked, rhs, rcond=None))],
        ),
        (
            "quintic from 6 boundary conditions (3.4)",
            lambda: Polynomial.from_boundary_conditions(conditions),
            [
                (
                    "scipy BPoly.from_derivatives",
                    lambda: scipy.interpolate.BPoly.from_derivatives(
                        [0.0, 0.4], [[0.1, 0.0, 0.0], [0.3, 0.2, 0.0]]
                    ),
                )
            ],
        ),
        (
            "orientation spline sample, 3 derivatives",
            lambda: spline.evaluate(1.3),
            [
                (
                    "scipy RotationSpline",
                    lambda: [scipy_spline(1.3, order) for order in (0, 1, 2)],
                )
            ],
        ),
        (
            "quaternion tracking -> omega_dot (3.31-3.42)",
            lambda: angular_acceleration_command(zeta, np.ones(3), reference, gains),
            [],
        ),
        (
            f"constraint attractors, {n_joints} joints (3.9-3.13)",
            lambda: feasible_acceleration(qdd, acceleration_bounds(q, qd, limits, poles)),
            [],
        ),
    ]

    print(f"{'operation':46s} {'footfall':>10s}   {'peer':28s} {'peer':>10s} {'ratio':>7s}")
    for name, ours, peers in rows:
        ours_us = median_us(ours)
        if not peers:
            print(f"{name:46s} {ours_us:8.2f}µs   {'(no peer)':28s}")
        for i, (peer_name, peer) in enumerate(peers):
            peer_us = median_us(peer)
            label = name if i == 0 else ""
            ours_text = f"{ours_us:8.2f}µs" if i == 0 else ""
            print(
                f"{label:46s} {ours_text:>10s}   {peer_name:28s} {peer_us:8.2f}µs "
                f"{ours_us / peer_us:7.2f}"
            )


if __name__ == "__main__":
    main()
