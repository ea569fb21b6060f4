"""Point mass with two massless point feet, walking or running (thesis Sec. 5.4.1, 6.8.1).

The robot is a point mass. While the command names a support foot, the leg through that
foot pushes only along itself: the desired contact force is projected onto the leg
(5.87)/(6.46) and a pull becomes zero; with no support (running flight) no force acts. A
foot lands at the first tick it supports, where the controller's footholds put it, on the
terrain there. Perturbation forces and pushes are unknown to the controller.

Integration: fixed step Δt (1 ms by default). The controller's force is held over each
step (zero-order hold), so the CoM acceleration is constant within a step and the update
x += ẋΔt + ½ẍΔt², ẋ += ẍΔt is exact for it.

The loop itself (leg force, step, log) is compiled (``footfall._core.PointMassLoop``); a
controller with compiled ticks (:class:`TickedController`, the DCM walker) runs there too
between its events, and Python sees only the ticks at which its plan changes.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from footfall import _core
from footfall._checks import as_positive_duration
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY_VECTOR, CentroidalCommand, ComState
from footfall.errors import InfeasibleGaitError, NonFiniteValueError
from footfall.footsteps import Terrain
from footfall.sim.perturbations import Perturbation, Push, perturbation_force, pushes_between

Controller = Callable[[float, ComState, FloatArray], CentroidalCommand]
"""update(t [s], CoM state, external force applied over the last step [N]) → command."""


@runtime_checkable
class TickedController(Protocol):
    """A controller whose ticks between its events may run compiled.

    ``compiled_ticks`` is a ``footfall._core.CompiledTicks`` that gives, until it reports an
    event due, the same force and diagnostics as ``update`` would, and advances the same
    state (the walker's :attr:`~footfall.walking.WalkingController.compiled_ticks`); None
    where every tick needs ``update``. The stance foot does not change between events.
    """

    @property
    def compiled_ticks(self) -> _core.CompiledTicks | None:
        """The compiled ticks, or None."""
        ...

    def update(self, t: float, com: ComState, applied: FloatArray) -> CentroidalCommand:
        """Return the command at ``t`` [s], as a :data:`Controller` does."""
        ...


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

    time: FloatArray
    com: FloatArray
    com_velocity: FloatArray
    stance_foot: FloatArray  # NaN in flight
    applied_force: FloatArray
    perturbation: FloatArray
    diagnostics: dict[str, FloatArray]
    footholds: FloatArray
    fell: bool = False
    fall_reason: str = ""

    def arrays(self) -> dict[str, FloatArray]:
        """Return every series as an array, diagnostics included."""
        series = {
            "time": self.time,
            "com": self.com,
            "com_velocity": self.com_velocity,
            "stance_foot": self.stance_foot,
            "applied_force": self.applied_force,
            "perturbation": self.perturbation,
            "footholds": self.footholds,
        }
        series.update(self.diagnostics)
        return series


def simulate_point_mass(
    controller: Controller | TickedController,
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
        leg applied over the previous step; or a :class:`TickedController`, whose compiled
        ticks run between its events without Python.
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
    update: Controller = (
        controller.update if isinstance(controller, TickedController) else controller
    )
    compiled = controller.compiled_ticks if isinstance(controller, TickedController) else None
    times = np.arange(steps + 1) * step  # t = k Δt, as each tick computes it
    forces = [p for p in perturbations if not isinstance(p, Push)]
    pushes = [p for p in perturbations if isinstance(p, Push)]
    loop = _core.PointMassLoop(
        mass=mass,
        dt=step,
        steps=steps,
        project=project,
        position=initial.position,
        velocity=initial.velocity,
        gravity=GRAVITY_VECTOR,
        forces=perturbation_force(forces, times) if forces else _NO_ROWS,
        kicks=_push_kicks(pushes, step, steps) if pushes else _NO_ROWS,
        diagnostic_size=0 if compiled is None else compiled.diagnostic_size,
    )
    run = _Run(loop, terrain, falls)
    feet: dict[int, tuple[int, FloatArray]] = {}  # footstep index: (tick of landing, foothold)
    reported = 0  # the thousands of ticks reported to ``progress``

    def report() -> None:
        nonlocal reported
        if progress is not None and loop.tick // 1000 > reported:
            reported = loop.tick // 1000
            progress(loop.tick / steps)

    while True:
        if compiled is not None and loop.tick < steps:
            until = min(run.checked + FALL_CHECK_TICKS, steps)
            loop.run(compiled, until)
            if loop.tick == until < steps:  # no event: the batch is done
                if run.check(loop.tick):
                    break
                report()
                continue
        k = loop.tick  # the controller's own update: an event, the last tick, or no compiled tick
        try:
            command = update(
                k * step, ComState.unchecked(loop.position, loop.velocity), loop.applied
            )
        except InfeasibleGaitError as error:
            run.fell, run.fall_reason = True, f"no feasible plan: {error}"
            break
        foot = None
        if command.support:
            index = command.support[0]
            if index not in feet:  # touch-down: the foot lands on the terrain
                target = command.footholds[index]
                height = terrain.height_at(target[0], target[1])
                feet[index] = (k, np.array([target[0], target[1], height]))
            foot = feet[index][1]
        loop.record(command.external_force, foot, run.diagnostics(command, compiled is not None))
        if (k == steps or k + 1 - run.checked >= FALL_CHECK_TICKS) and run.check(k + 1):
            break
        if k == steps:
            break
        loop.advance()
        report()
    if run.fell and run.fall_reason.startswith("no feasible plan"):
        run.check(loop.tick)  # a fall may have come first
    return run.log(feet)


class _Run:
    """The log of one run as its loop fills it: fall checks, the diagnostics' layout."""

    def __init__(self, loop: _core.PointMassLoop, terrain: Terrain, falls: FallCriteria) -> None:
        self.loop = loop
        self.terrain = terrain
        self.falls = falls
        self.checked = 0  # rows checked for a fall
        self.kept: int | None = None  # rows kept once a fall cut the log
        self.fell = False
        self.fall_reason = ""
        self._layout: tuple[tuple[str, tuple[int, ...]], ...] | None = None  # compiled only
        self._series: dict[str, list[FloatArray]] = {}  # of a controller without compiled ticks

    def diagnostics(self, command: CentroidalCommand, compiled: bool) -> FloatArray | None:
        """Return the row of the command's diagnostics for a compiled log, or keep them."""
        if not compiled:
            for name, value in command.diagnostics.items():
                self._series.setdefault(name, []).append(value)
            return None
        if self._layout is None:
            self._layout = tuple((n, np.shape(v)) for n, v in command.diagnostics.items())
        return np.concatenate([np.ravel(command.diagnostics[n]) for n, _ in self._layout])

    def check(self, rows: int) -> bool:
        """Check the rows from the last check up to ``rows`` for a fall; cut the log at the first.

        A tick whose CoM is too close to the ground counts as that, even if its leg is also
        overstretched. Returns whether the robot fell.

        Raises
        ------
        NonFiniteValueError
            The CoM state became NaN or infinite before any fall (the controller commanded
            such a force).
        """
        start, loop = self.checked, self.loop
        if self.kept is not None or rows <= start:
            return self.kept is not None
        com, velocity = loop.com[start:rows], loop.com_velocity[start:rows]
        finite = np.isfinite(com).all(axis=1) & np.isfinite(velocity).all(axis=1)
        good = int(np.argmin(finite)) if not finite.all() else len(com)  # before any non-finite
        com = com[:good]
        leg = com - loop.stance_foot[start : start + good]  # NaN in flight: no fall
        too_low = com[:, 2] - self.terrain.height(com[:, 0], com[:, 1]) < self.falls.min_height
        overstretched = np.einsum("ij,ij->i", leg, leg) > self.falls.max_leg_length**2
        fallen = np.nonzero(too_low | overstretched)[0]
        self.checked = rows
        if fallen.size == 0:
            if good < finite.size:
                at = loop.times[start + good]
                raise NonFiniteValueError(f"the CoM state became NaN or infinite at t = {at} s")
            return False
        first = int(fallen[0])
        self.kept = start + first + 1
        self.fell = True
        self.fall_reason = "CoM too close to the ground" if too_low[first] else "leg overstretched"
        return True

    def log(self, feet: dict[int, tuple[int, FloatArray]]) -> SimulationLog:
        """Return the log of the rows recorded (cut at a fall), with the feet that landed."""
        loop = self.loop
        rows = self.kept if self.kept is not None else self.checked
        diagnostics = {name: np.array(values[:rows]) for name, values in self._series.items()}
        if self._layout is not None:
            block, column = loop.diagnostics[:rows], 0
            for name, shape in self._layout:
                width = int(np.prod(shape))
                diagnostics[name] = block[:, column : column + width].reshape(rows, *shape).copy()
                column += width
        footholds = [feet[i][1] for i in sorted(feet) if feet[i][0] < rows]
        return SimulationLog(
            time=loop.times[:rows].copy(),
            com=loop.com[:rows].copy(),
            com_velocity=loop.com_velocity[:rows].copy(),
            stance_foot=loop.stance_foot[:rows].copy(),
            applied_force=loop.applied_force[:rows].copy(),
            perturbation=loop.perturbation[:rows].copy(),
            diagnostics=diagnostics,
            footholds=np.array(footholds).reshape(-1, 3),
            fell=self.fell,
            fall_reason=self.fall_reason,
        )


def _push_kicks(pushes: Sequence[Push], step: float, steps: int) -> FloatArray:
    """Return the summed velocity change [m/s] of the pushes that end each tick, per tick.

    Tick k, from t = k Δt, ends with the pushes of t ≤ time < t + Δt, the test of
    :func:`~footfall.sim.perturbations.pushes_between` made here for the ticks near each
    push only. Shape (steps + 1, 3).
    """
    kicks = np.zeros((steps + 1, 3))
    done: set[int] = set()
    for push in pushes:
        near = round(push.time / step)
        for k in range(max(0, near - 2), min(near + 3, steps + 1)):
            if k not in done and k * step <= push.time < k * step + step:
                kicks[k] = pushes_between(pushes, k * step, k * step + step)
                done.add(k)
    return kicks


_NO_ROWS = np.zeros((0, 3))  # no perturbation force, or no push

FALL_CHECK_TICKS = 200
"""Ticks between fall checks, each over the ticks since the last.

The ground under the CoM and the legs' lengths are checked for many ticks at once (a
terrain evaluates arrays about as fast as one point); a fall found inside a batch cuts the
log back to its first tick, so the run ends where a check at every tick would have ended
it.
"""
