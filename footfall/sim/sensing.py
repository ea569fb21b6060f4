"""What the controller measures of MuJoCo's state: late and noisy (a scenario's ``[sensing]``).

A :class:`Sensor` turns the true state (q, v), Pinocchio's convention, into the measured
one: the state of ``latency`` [s] earlier (whole ticks; until then the first state), with
Gaussian noise of the given standard deviations, independent per axis and tick, on the
base position [m], the base orientation (a rotation vector δ [rad] in the base frame:
R_measured = R exp(δ̂)), the base velocity (linear [m/s] and angular [rad/s], base frame)
and the joint encoders (positions [rad], velocities [rad/s]).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.sim.signals import DelayLine, whole_ticks


@dataclass(frozen=True)
class Sensing:
    """Latency and noise of the measured state (noise: standard deviations, per axis).

    Attributes
    ----------
    base_position
        [m] on the base position.
    base_velocity
        [m/s, rad/s] on the base's linear and angular velocity.
    seed
        Of the random generator (>= 0).
    base_orientation
        [rad] on the base orientation (a rotation vector in the base frame).
    joint_position, joint_velocity
        [rad], [rad/s] on the joint encoders.
    latency
        [s] between the world's state and the controller's measurement of it.
    """

    base_position: float = 0.0
    base_velocity: float = 0.0
    seed: int = 0
    base_orientation: float = 0.0
    joint_position: float = 0.0
    joint_velocity: float = 0.0
    latency: float = 0.0

    def __post_init__(self) -> None:
        for name in (
            "base_position",
            "base_velocity",
            "base_orientation",
            "joint_position",
            "joint_velocity",
            "latency",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise InvalidInputError(f"sensing {name} must be finite and >= 0, got {value}")
        if self.seed < 0:
            raise InvalidInputError(f"a sensing seed must be >= 0, got {self.seed}")

    @property
    def noisy(self) -> bool:
        """Whether any noise is added."""
        return bool(
            self.base_position
            or self.base_velocity
            or self.base_orientation
            or self.joint_position
            or self.joint_velocity
        )

    def summary(self) -> str:
        """Return the latency and noise in a few words (empty when exact)."""
        parts = [f"{1e3 * self.latency:g} ms late"] if self.latency else []
        for name, value, unit in (
            ("base position", 1e3 * self.base_position, "mm"),
            ("base orientation", 1e3 * self.base_orientation, "mrad"),
            ("base velocity", self.base_velocity, "m/s, rad/s"),
            ("joint positions", self.joint_position, "rad"),
            ("joint velocities", self.joint_velocity, "rad/s"),
        ):
            if value:
                parts.append(f"{name} ± {value:g} {unit}")
        return ", ".join(parts)

    @property
    def exact(self) -> bool:
        """Whether the controller reads the state as it is (no noise, no latency)."""
        return not (self.noisy or self.latency)


EXACT = Sensing()
"""No sensing noise: the controller reads MuJoCo's state as it is."""


class Sensor:
    """Measures the true state as a :class:`Sensing` says, one call per tick of ``dt`` [s].

    Raises
    ------
    InvalidInputError
        A latency that is not a whole number of ticks.
    """

    def __init__(self, sensing: Sensing, dt: float) -> None:
        self.sensing = sensing
        self.latency_ticks = whole_ticks(sensing.latency, dt, "sensing latency")
        self._delay: DelayLine[tuple[FloatArray, FloatArray]] = DelayLine(self.latency_ticks)
        self._rng = np.random.default_rng(sensing.seed)

    def __call__(self, q: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Return the measured (q, v) for this tick's true ones (Pinocchio's free flyer)."""
        s, rng = self.sensing, self._rng
        late_q, late_v = self._delay((q.copy(), v.copy()))
        q, v = late_q.copy(), late_v.copy()
        # Drawn in this order, each only where its noise is set: a scenario with base noise
        # alone draws the numbers it drew before orientation and encoder noise existed.
        if s.base_position or s.base_velocity:
            q[:3] += rng.normal(scale=s.base_position, size=3)
            v[:6] += rng.normal(scale=s.base_velocity, size=6)
        if s.base_orientation:
            turn = Rotation.from_rotvec(rng.normal(scale=s.base_orientation, size=3))
            q[3:7] = (Rotation.from_quat(q[3:7]) * turn).as_quat()  # x, y, z, w both
        if s.joint_position:
            q[7:] += rng.normal(scale=s.joint_position, size=q.size - 7)
        if s.joint_velocity:
            v[6:] += rng.normal(scale=s.joint_velocity, size=v.size - 6)
        return q, v
