"""Point mass with two massless point feet, walking or running (thesis Sec. 5.4.1, 6.8.1).

The robot is a point mass. While the command names a support foot, the leg through that
foot pushes only along itself: the desired contact force is projected onto the leg
(5.87)/(6.46) and a pull becomes zero; with no support (running flight) no force acts. A
foot lands at the first tick it supports, where the controller's footholds put it, on the
terrain there. Perturbation forces and pushes are unknown to the controller.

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
from footfall.centroidal import GRAVITY_VECTOR, CentroidalCommand, ComState, point_foot_leg_force
from footfall.errors import InfeasibleGaitError, NonFiniteValueError
from footfall.footsteps import Terrain
from footfall.sim.perturbations import Perturbation, Push, perturbation_force, pushes_between

Controller = Callable[[float, ComState, FloatArray], CentroidalCommand]
"""update(t [s], CoM state, external force applied over the last step [N]) → command."""


@dataclass(frozen=True)
class FallCriteria:
    """When the point-mass robot counts as fallen.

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
            "perturbation": np.array(self.perturbation),
            "footholds": self.footholds,
        }
        series.update({name: np.array(values) for name, values in self.diagnostics.items()})
        return series


def simulate_point_mass(
    controller: Controller,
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
    """Run the closed loop for ``duration`` [s] or until the robot falls.

    Parameters
    ----------
    controller
        Called once per step with the time, the true CoM state and the external force the
        leg applied over the previous step.
    initial
        CoM state at t = 0.
    mass
        m [kg].
    project
        Project the desired force onto the leg; False applies it as commanded (the
        force-focus experiment of Fig. 6.12).
    progress
        Called now and then with the fraction done.
    """
    step = as_positive_duration(dt, "dt")
    steps = round(as_positive_duration(duration, "duration") / step)
    falls = falls or FallCriteria()
    half_step_squared = 0.5 * step**2
    # x and ẋ are new arrays each tick, never changed in place: the log keeps them as rows.
    x, xd = initial.position.copy(), initial.velocity.copy()
    log = SimulationLog()
    feet: dict[int, tuple[int, FloatArray]] = {}  # footstep index: (tick of landing, foothold)
    force = _ZERO
    kicks = _push_ticks([p for p in perturbations if isinstance(p, Push)], step)
    forces = [p for p in perturbations if not isinstance(p, Push)]
    checked = 0  # ticks checked for a fall
    for k in range(steps + 1):
        t = k * step
        try:
            command = controller(t, ComState.unchecked(x, xd), force)
        except InfeasibleGaitError as error:
            log.fell, log.fall_reason = True, f"no feasible plan: {error}"
            break
        force, foot = _ZERO, _NO_FOOT
        if command.support:
            index = command.support[0]
            if index not in feet:  # touch-down: the foot lands on the terrain
                target = command.footholds[index]
                height = terrain.height_at(target[0], target[1])
                feet[index] = (k, np.array([target[0], target[1], height]))
            foot = feet[index][1]
            desired = command.external_force
            force = point_foot_leg_force(desired, x, foot) if project else desired.copy()
        disturbance = perturbation_force(forces, t) if forces else _ZERO
        log.time.append(t)
        log.com.append(x)
        log.com_velocity.append(xd)
        log.stance_foot.append(foot)
        log.applied_force.append(force)
        log.perturbation.append(disturbance)
        for name, value in command.diagnostics.items():
            log.diagnostics.setdefault(name, []).append(value)
        if k == steps or k - checked >= FALL_CHECK_TICKS:
            checked = _check_falls(log, terrain, falls, checked)
        if log.fell or k == steps:
            break
        # Zero terms skipped (a tick without perturbation, a flight): the same accelerations.
        total = force if disturbance is _ZERO else force + disturbance
        acceleration = GRAVITY_VECTOR if total is _ZERO else total / mass + GRAVITY_VECTOR
        x = x + step * xd + half_step_squared * acceleration
        xd = xd + step * acceleration
        kick = kicks.get(k)
        if kick is not None:
            xd = xd + kick
        if progress is not None and k % 1000 == 0:
            progress(k / steps)
    if log.fell and log.fall_reason.startswith("no feasible plan"):
        _check_falls(log, terrain, falls, checked)  # a fall may have come first
    landed = len(log.time)
    log.footholds = np.array([feet[i][1] for i in sorted(feet) if feet[i][0] < landed]).reshape(
        -1, 3
    )
    return log


def _push_ticks(pushes: Sequence[Push], step: float) -> dict[int, FloatArray]:
    """Return the summed velocity change [m/s] of the pushes that end each tick, by tick.

    Tick k, from t = k Δt, ends with the pushes of t ≤ time < t + Δt, the test of
    :func:`~footfall.sim.perturbations.pushes_between` made here once for the ticks near
    each push instead of at every tick.
    """
    ticks: dict[int, FloatArray] = {}
    for push in pushes:
        near = round(push.time / step)
        for k in range(max(0, near - 2), near + 3):
            if k not in ticks and k * step <= push.time < k * step + step:
                ticks[k] = pushes_between(pushes, k * step, k * step + step)
    return ticks


_ZERO = np.zeros(3)
_ZERO.flags.writeable = False  # shared by the log's rows
_NO_FOOT = np.full(3, np.nan)  # the stance foot of a tick in flight
_NO_FOOT.flags.writeable = False

FALL_CHECK_TICKS = 50
"""Ticks between fall checks, each over the ticks since the last.

The ground under the CoM and the legs' lengths are checked for many ticks at once (a
terrain evaluates arrays about as fast as one point); a fall found inside a batch cuts the
log back to its first tick, so the run ends where a check at every tick would have ended
it.
"""


def _check_falls(log: SimulationLog, terrain: Terrain, falls: FallCriteria, checked: int) -> int:
    """Check the ticks from ``checked`` on for a fall; cut the log at the first.

    A tick whose CoM is too close to the ground counts as that, even if its leg is also
    overstretched. Returns the number of ticks checked.

    Raises
    ------
    NonFiniteValueError
        The CoM state became NaN or infinite before any fall (the controller commanded
        such a force).
    """
    com = np.array(log.com[checked:])
    if com.size == 0:
        return checked
    velocity = np.array(log.com_velocity[checked:])
    finite = np.isfinite(com).all(axis=1) & np.isfinite(velocity).all(axis=1)
    rows = int(np.argmin(finite)) if not finite.all() else len(com)  # before any non-finite
    com = com[:rows]
    leg = com - np.array(log.stance_foot[checked : checked + rows])  # NaN in flight: no fall
    too_low = com[:, 2] - terrain.height(com[:, 0], com[:, 1]) < falls.min_height
    overstretched = np.einsum("ij,ij->i", leg, leg) > falls.max_leg_length**2
    fallen = np.nonzero(too_low | overstretched)[0]
    if fallen.size == 0:
        if rows < finite.size:
            at = log.time[checked + rows]
            raise NonFiniteValueError(f"the CoM state became NaN or infinite at t = {at} s")
        return len(log.com)
    first = int(fallen[0])
    end = checked + first + 1
    del log.time[end:]
    arrays = [log.com, log.com_velocity, log.stance_foot, log.applied_force, log.perturbation]
    for values in [*arrays, *log.diagnostics.values()]:
        del values[end:]
    log.fell = True
    log.fall_reason = "CoM too close to the ground" if too_low[first] else "leg overstretched"
    return end
