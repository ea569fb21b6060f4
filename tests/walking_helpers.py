"""Shared fixtures of the walking tests: plans and a plain CoM integrator."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from footfall.footsteps import (
    ContactSequence,
    CraterTerrain,
    FlatTerrain,
    Footstep,
    finite_foot_sequence,
    point_foot_sequence,
    straight_walk,
)
from footfall.walking.dcm import gravity_force

MASS = 60.0  # [kg]
DZ_VRP = 0.8  # [m]


def crater_footsteps(steps: int = 8) -> tuple[Footstep, ...]:
    return straight_walk(steps, 0.3, 0.2, 0.5, CraterTerrain())


def finite_sequence(steps: int = 6) -> ContactSequence:
    return finite_foot_sequence(crater_footsteps(steps), 0.15, 0.05, 0.08, 1.0)


def point_sequence(steps: int = 6) -> ContactSequence:
    return point_foot_sequence(straight_walk(steps, 0.3, 0.2, 0.5, FlatTerrain()), 0.5)


def integrate_com(
    force: Callable[[float, np.ndarray, np.ndarray], np.ndarray],
    x0: np.ndarray,
    v0: np.ndarray,
    duration: float,
    dt: float = 1e-4,
    disturbance: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ẍ = (F_ext(t, x, ẋ) + F_g + F_disturbance)/m with the force held over each step."""
    x, v = x0.astype(float), v0.astype(float)
    extra = np.zeros(3) if disturbance is None else disturbance
    times, xs, vs = [0.0], [x], [v]
    for k in range(round(duration / dt)):
        t = k * dt
        a = (force(t, x, v) + gravity_force(MASS) + extra) / MASS
        x = x + dt * v + 0.5 * dt**2 * a
        v = v + dt * a
        times.append((k + 1) * dt)
        xs.append(x)
        vs.append(v)
    return np.array(times), np.array(xs), np.array(vs)
