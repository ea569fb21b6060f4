"""Prismatic inverted pendulum with two massless point feet (thesis Sec. 5.4.1).

The robot is a point mass. The stance leg pushes only along the line from the foot to the
CoM, with the desired eCMP projected onto that line by (5.87), and never pulls. At each
planned touchdown the stance switches to the next foothold, placed where the controller
targets it at that instant, on the terrain. Perturbation forces and pushes are unknown to
the controller.

Integration: fixed step Δt (1 ms by default). The controller's force is held over each
step (zero-order hold), so the CoM acceleration is constant within a step and the update
x += ẋΔt + ½ẍΔt², ẋ += ẍΔt is exact for it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from footfall._checks import as_positive_duration
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY_VECTOR, CentroidalCommand, ComState
from footfall.footsteps import Terrain
from footfall.sim.perturbations import Perturbation, perturbation_force, pushes_between
from footfall.walking.dcm import external_force_from_ecmp, time_constant
from footfall.walking.step_adjustment import point_foot_feasible_ecmp

Controller = Callable[[float, ComState, FloatArray], CentroidalCommand]
"""update(t [s], CoM state, external force applied over the last step [N]) → command."""


@dataclass(frozen=True)
class FallCriteria:
    """When the point-mass walker counts as fallen.

    Attributes
    ----------
    min_height
        Least CoM height above the ground under it [m].
    max_leg_length
        Largest distance from the CoM to the stance foot [m].
    """

    min_height: float = 0.3
    max_leg_length: float = 1.6


@dataclass
class SimulationLog:
    """Time series of a point-mass run, one row per control tick."""

    time: list[float] = field(default_factory=list)
    com: list[FloatArray] = field(default_factory=list)
    com_velocity: list[FloatArray] = field(default_factory=list)
    stance_foot: list[FloatArray] = field(default_factory=list)
    applied_force: list[FloatArray] = field(default_factory=list)
    ecmp_realised: list[FloatArray] = field(default_factory=list)
    perturbation: list[FloatArray] = field(default_factory=list)
    diagnostics: dict[str, list[FloatArray]] = field(default_factory=dict)
    footholds: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    fell: bool = False
    fall_reason: str = ""

    def arrays(self) -> dict[str, FloatArray]:
        """Return every series as an array, diagnostics included."""
        series = {
            "time": np.array(self.time),
            "com": np.array(self.com),
            "com_velocity": np.array(self.com_velocity),
            "stance_foot": np.array(self.stance_foot),
            "applied_force": np.array(self.applied_force),
            "ecmp_realised": np.array(self.ecmp_realised),
            "perturbation": np.array(self.perturbation),
            "footholds": self.footholds,
        }
        series.update({name: np.array(values) for name, values in self.diagnostics.items()})
        return series


def simulate_point_mass_walking(
    controller: Controller,
    initial: ComState,
    mass: float,
    dz_vrp: float,
    terrain: Terrain,
    duration: float,
    perturbations: Sequence[Perturbation] = (),
    dt: float = 1e-3,
    falls: FallCriteria | None = None,
    progress: Callable[[float], None] | None = None,
) -> SimulationLog:
    """Run the closed loop for ``duration`` [s] or until the walker falls.

    Parameters
    ----------
    controller
        Called once per step with the time, the true CoM state and the external force
        the leg applied over the previous step.
    initial
        CoM state at t = 0.
    mass, dz_vrp
        m [kg] and Δz_vrp [m], to turn the desired force into an eCMP and back.
    progress
        Called now and then with the fraction done.
    """
    step = as_positive_duration(dt, "dt")
    steps = round(as_positive_duration(duration, "duration") / step)
    falls = falls or FallCriteria()
    b = time_constant(dz_vrp)
    x, xd = initial.position.copy(), initial.velocity.copy()
    applied = -mass * GRAVITY_VECTOR
    stance_index: int | None = None
    stance = np.zeros(3)
    log = SimulationLog()
    command: CentroidalCommand | None = None
    for k in range(steps + 1):
        t = k * step
        command = controller(t, ComState(x, xd), applied)
        support = command.support[0]
        if support != stance_index:
            target = command.footholds[support]
            stance = np.array([target[0], target[1], terrain.height_at(target[0], target[1])])
            stance_index = support
        ground = terrain.height_at(x[0], x[1])
        if x[2] - ground < falls.min_height:
            log.fell, log.fall_reason = True, f"CoM {x[2] - ground:.2f} m above the ground"
        elif np.linalg.norm(x - stance) > falls.max_leg_length:
            log.fell, log.fall_reason = True, "leg overstretched"
        ecmp_des = x - b**2 / mass * command.external_force
        ecmp = point_foot_feasible_ecmp(x, ecmp_des, stance)  # (5.87)
        applied = external_force_from_ecmp(x, ecmp, mass, b)
        disturbance = perturbation_force(perturbations, t)
        log.time.append(t)
        log.com.append(x.copy())
        log.com_velocity.append(xd.copy())
        log.stance_foot.append(stance.copy())
        log.applied_force.append(applied)
        log.ecmp_realised.append(ecmp)
        log.perturbation.append(disturbance)
        for name, value in command.diagnostics.items():
            log.diagnostics.setdefault(name, []).append(value)
        if log.fell or k == steps:
            break
        acceleration = (applied + disturbance) / mass + GRAVITY_VECTOR
        x = x + step * xd + 0.5 * step**2 * acceleration
        xd = xd + step * acceleration + pushes_between(perturbations, t, t + step)
        if progress is not None and k % 1000 == 0:
            progress(k / steps)
    if command is not None:
        log.footholds = command.footholds
    return log
