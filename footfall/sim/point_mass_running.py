"""Point mass with two massless point feet, running (thesis Sec. 6.8.1).

In stance the leg pushes only along the line from the foot to the CoM: the desired force is
projected by (6.46) and a pull becomes zero; in flight no force acts. A foot lands where
the controller targets it at touch-down, on the terrain there. Integration as in the
walking simulator: force held over each 1 ms step, exact for the constant acceleration.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from footfall._checks import as_positive_duration
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY_VECTOR, CentroidalCommand, ComState
from footfall.errors import InfeasibleGaitError
from footfall.footsteps import Terrain
from footfall.sim.perturbations import Perturbation, perturbation_force, pushes_between
from footfall.sim.point_mass import FallCriteria, SimulationLog

RunningControl = Callable[[float, ComState, FloatArray], CentroidalCommand]
"""update(t [s], CoM state, external force applied over the last step [N]) → command."""


def project_to_leg(force: FloatArray, com: FloatArray, foot: FloatArray) -> FloatArray:
    """Return F_ext,f = u uᵀ F_ext,des (6.46) [N], zero where it would pull the CoM to the foot.

    u is the unit vector from the CoM to the foot.
    """
    leg = foot - com
    u = leg / np.linalg.norm(leg)
    along = float(u @ force)
    return along * u if along < 0.0 else np.zeros(3)


def simulate_point_mass_running(
    controller: RunningControl,
    initial: ComState,
    mass: float,
    terrain: Terrain,
    duration: float,
    perturbations: Sequence[Perturbation] = (),
    dt: float = 1e-3,
    project: bool = True,
    falls: FallCriteria | None = None,
    progress: Callable[[float], None] | None = None,
) -> SimulationLog:
    """Run the running closed loop for ``duration`` [s] or until the runner falls.

    Parameters
    ----------
    project
        Project the desired force onto the leg (6.46); False applies it as commanded
        (the force-focus experiment of Fig. 6.12).
    """
    step = as_positive_duration(dt, "dt")
    steps = round(as_positive_duration(duration, "duration") / step)
    falls = falls or FallCriteria()
    x, xd = initial.position.copy(), initial.velocity.copy()
    log = SimulationLog()
    feet: dict[int, FloatArray] = {}
    command: CentroidalCommand | None = None
    force = np.zeros(3)
    for k in range(steps + 1):
        t = k * step
        try:
            command = controller(t, ComState(x, xd), force)
        except InfeasibleGaitError as error:
            log.fell, log.fall_reason = True, f"no feasible plan: {error}"
            break
        force = np.zeros(3)
        foot = np.full(3, np.nan)
        if command.support:
            index = command.support[0]
            if index not in feet:  # touch-down: the foot lands on the terrain
                target = command.footholds[index]
                feet[index] = np.array(
                    [target[0], target[1], terrain.height_at(target[0], target[1])]
                )
            foot = feet[index]
            force = (
                project_to_leg(command.external_force, x, foot)
                if project
                else command.external_force
            )
            if np.linalg.norm(x - foot) > falls.max_leg_length:
                log.fell, log.fall_reason = True, "leg overstretched"
        if x[2] - terrain.height_at(x[0], x[1]) < falls.min_height:
            log.fell, log.fall_reason = True, "CoM too close to the ground"
        disturbance = perturbation_force(perturbations, t)
        log.time.append(t)
        log.com.append(x.copy())
        log.com_velocity.append(xd.copy())
        log.stance_foot.append(foot)
        log.applied_force.append(force)
        log.ecmp_realised.append(command.external_force.copy())
        log.perturbation.append(disturbance)
        for name, value in command.diagnostics.items():
            log.diagnostics.setdefault(name, []).append(value)
        if log.fell or k == steps:
            break
        acceleration = (force + disturbance) / mass + GRAVITY_VECTOR
        x = x + step * xd + 0.5 * step**2 * acceleration
        xd = xd + step * acceleration + pushes_between(perturbations, t, t + step)
        if progress is not None and k % 1000 == 0:
            progress(k / steps)
    if command is not None:
        log.footholds = np.array([feet[i] for i in sorted(feet)])
    return log
