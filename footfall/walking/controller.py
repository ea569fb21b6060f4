"""The DCM walking controller: planner, tracking, observer, leaning and step adjustment.

One object per walk. Each control tick, :meth:`WalkingController.update` takes the time and
the CoM state and returns a :class:`~footfall.centroidal.CentroidalCommand`: the external
force for the contacts, the current support and the footholds (placed, targeted, planned).

Footholds: a footstep is *placed* at its touchdown time, at its target of that instant,
and stays there. The reference is always planned through the placed footsteps and the
*planned* positions of the others, so after a perturbation the plan routes the DCM back
onto the original footsteps while step adjustment moves only the next target.

Between its events (a phase change, a placement) a tick is the compiled core's
(``footfall._core.WalkerTick``: observer, reference, tracking law and the point-foot
adjustment clock); :meth:`WalkingController.update` handles the events in Python and
calls it, and a point-mass simulator runs it alone (:attr:`WalkingController.compiled_ticks`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array, as_scalar
from footfall._typing import FloatArray
from footfall.centroidal import CentroidalCommand, ComState, point_foot_leg_force
from footfall.errors import InvalidGainError, InvalidInputError
from footfall.footsteps import ContactSequence, FlatTerrain, Footstep, Gait, Terrain
from footfall.walking.dcm import gravity_force, time_constant
from footfall.walking.observer import DisturbanceObserver
from footfall.walking.planner import DcmPlanner, PhaseConstants
from footfall.walking.step_adjustment import (
    adjustment_gains,
    point_foot_target,
    step_adjustment,
)
from footfall.walking.tracking import DcmTracker, DcmTrackingGains, lean_offset

DIAGNOSTICS = (
    "dcm",  # ξ = x + b ẋ (5.20)
    "dcm_ref",  # ξ_ref,1 (5.44)
    "dcm_target",  # the reference shifted by leaning (5.79)
    "dcm_ref_velocity",  # ξ̇_ref,1 (5.45)
    "vrp_ref",  # r_vrp,ref,1 (5.38)
    "ecmp_ref",  # r_ecmp,ref,1 (5.34)
    "vrp_des",  # r_vrp,des (5.47)
    "ecmp_des",  # r_ecmp,des
    "force_estimate",  # F̂ (5.75)
)
"""The names of a walking command's diagnostics, each a 3-vector [m, m/s or N], in order."""


class StepAdjustment(str, Enum):
    """How the next foothold reacts to DCM errors."""

    OFF = "off"
    OFFSET = "offset"  # (5.64)–(5.67)
    POINT_FOOT = "point_foot"  # Sec. 5.4.1, Fig. 5.10


@dataclass(frozen=True)
class WalkingParameters:
    """Model and gains of the walking controller.

    Attributes
    ----------
    mass
        m [kg].
    dz_vrp
        Δz_vrp [m], VRP height above the eCMP (about the CoM height over the ground).
    dcm_gain
        k_ξ [1/s] of (5.61).
    dcm_poles
        λ₁, λ₂ [1/s] for the general law (5.47)–(5.53) instead of k_ξ; None for (5.61).
    preview
        n_prev, phases in the planner's view; None for the whole plan.
    observer_gain
        k_F [1/s] of (5.70).
    observer_force_limit
        Largest estimated force [N].
    leaning
        Use the force estimate: lean into it (5.78)–(5.86). Otherwise the observer runs
        for the record only and (5.63) is applied.
    step_adjustment
        See :class:`StepAdjustment`.
    max_adjustment
        Largest horizontal distance of an adjusted foothold from the plan [m]. Unlimited by
        default: the reduced model has no leg whose reach would bound it, and the thesis's
        point-foot step adjustment (Sec. 5.4.1, Fig. 5.9–5.10) is unconstrained. A robot's
        reach is its description's ``max_step_adjustment`` (0.2 m unless it says otherwise),
        which the whole-body walk passes in instead.
    prediction_step
        Integration step of the point-foot state prediction [s].
    adjustment_period
        How often the point-foot target is recomputed [s].
    initial_dz_vrp
        The VRP height above the eCMP at the start [m], blended to Δz_vrp over the first
        phase (:class:`~footfall.walking.planner.DcmPlanner`): a robot that walks lower
        than it stands; None: Δz_vrp.
    """

    mass: float
    dz_vrp: float
    dcm_gain: float = 4.0
    dcm_poles: tuple[float, float] | None = None
    preview: int | None = 4
    observer_gain: float = 10.0
    observer_force_limit: float = math.inf
    leaning: bool = True
    step_adjustment: StepAdjustment = StepAdjustment.OFF
    max_adjustment: float = math.inf  # see above: a robot's reach comes from its description
    prediction_step: float = 0.01
    adjustment_period: float = 0.01
    initial_dz_vrp: float | None = None

    def __post_init__(self) -> None:
        time_constant(self.dz_vrp)  # checks dz_vrp > 0
        positive = {
            "mass": self.mass,
            "dcm_gain": self.dcm_gain,
            "observer_gain": self.observer_gain,
            "observer_force_limit": self.observer_force_limit,
            "max_adjustment": self.max_adjustment,
            "prediction_step": self.prediction_step,
            "adjustment_period": self.adjustment_period,
        }
        if self.initial_dz_vrp is not None:
            positive["initial_dz_vrp"] = self.initial_dz_vrp
        for name, value in positive.items():
            if not value > 0.0:
                raise InvalidGainError(f"{name} must be positive, got {value}")
        if self.dcm_poles is None:
            DcmTrackingGains.from_dcm_gain(self.dcm_gain, 1.0)  # checks k_xi
        if self.preview is not None and self.preview < 1:
            raise InvalidInputError(f"preview must be at least one phase, got {self.preview}")


class WalkingController:
    """DCM walking over a footstep plan.

    Parameters
    ----------
    footsteps
        The planned footsteps, touchdown times increasing; the first is placed at its
        touchdown time.
    gait
        How footsteps become transition phases.
    parameters
        Model and gains.
    terrain
        Ground for adjusted footholds; None keeps the planned heights.
    initial_velocity
        CoM velocity at the first update [m/s], for the observer.
    targets_every_tick
        Compute the point-foot step adjustment at every one of its moments, so that the
        command's next foothold is always the current target (a swing foot follows it).
        False, for a point-mass simulator whose foot exists only once it lands: compute
        only the last one before each touch-down, at the touch-down, from the state kept
        at its moment — each adjustment depends only on that state, so the foot lands where
        it would have; in between the command shows the last target computed.
    """

    def __init__(
        self,
        footsteps: tuple[Footstep, ...],
        gait: Gait,
        parameters: WalkingParameters,
        terrain: Terrain | None = None,
        initial_velocity: npt.ArrayLike = (0.0, 0.0, 0.0),
        targets_every_tick: bool = True,
    ) -> None:
        if not footsteps:
            raise InvalidInputError("the walking plan has no footsteps")
        self.parameters = parameters
        self.gait = gait
        self.terrain = terrain
        self.planned = tuple(footsteps)
        gait.sequence(self.planned)  # refuse a bad plan now, not at the first tick
        self.planner = DcmPlanner(parameters.dz_vrp, parameters.preview, parameters.initial_dz_vrp)
        b = self.planner.b
        gains = (
            DcmTrackingGains.from_poles(*parameters.dcm_poles, b)
            if parameters.dcm_poles is not None
            else DcmTrackingGains.from_dcm_gain(parameters.dcm_gain, b)
        )
        self.tracker = DcmTracker(parameters.mass, parameters.dz_vrp, gains)
        observer = DisturbanceObserver(
            parameters.mass,
            parameters.observer_gain,
            initial_velocity,
            parameters.observer_force_limit,
        )
        self._footholds = np.array([f.position for f in self.planned])
        self._footholds.flags.writeable = False  # shared by the commands, see _set_foothold
        self._placed = 0
        self._next_fixed = False  # the next foothold is where its swing foot will land
        self._sequence_cache: tuple[int, ContactSequence, FloatArray, FloatArray] | None = None
        self.targets_every_tick = targets_every_tick
        # The tick between events: observer, reference, tracking, the adjustment clock.
        self._tick = _core.WalkerTick(
            self.tracker.law,
            parameters.dz_vrp,
            parameters.leaning,
            observer.core,
            parameters.adjustment_period,
            keep_snapshots=not targets_every_tick,
        )
        self._tick_phase: PhaseConstants | None = None  # the phase the tick was given
        self._phase: tuple[ContactSequence, FloatArray, FloatArray, int] | None = None
        self._phase_end = -math.inf  # _phase holds before this time, or a landing [s]
        self._update_tick_events()

    @property
    def compiled_ticks(self) -> _core.WalkerTick | None:
        """The compiled tick that stands for :meth:`update` until its next event.

        For a point-mass simulator that runs the ticks between events itself
        (:func:`~footfall.sim.point_mass.simulate_point_mass`); None while step adjustment
        needs Python at every tick (``OFFSET``, or point-foot targets every tick).
        """
        p = self.parameters
        per_tick = p.step_adjustment is StepAdjustment.OFFSET or (
            p.step_adjustment is StepAdjustment.POINT_FOOT and self.targets_every_tick
        )
        return None if per_tick else self._tick

    @property
    def placed_count(self) -> int:
        """How many footsteps have been placed."""
        return self._placed

    @property
    def footholds(self) -> FloatArray:
        """Placed footholds, then the next target, then the planned ones [m], shape (n, 3)."""
        return self._footholds.copy()

    def fix_next_foothold(self, position: npt.ArrayLike) -> None:
        """Fix the next footstep's foothold at ``position`` [m] until it is placed.

        For a swing foot that can no longer follow a moving target: the plan takes the
        foothold where the foot will land, and step adjustment leaves that footstep alone.

        Raises
        ------
        InvalidInputError
            Every footstep has been placed.
        """
        if self._placed >= len(self.planned):
            raise InvalidInputError("every footstep has been placed; none left to fix")
        self._set_foothold(as_array(position, "position", (3,)))
        self._next_fixed = True
        self._update_tick_events()

    def sequence(self) -> ContactSequence:
        """Return the contact sequence through the placed and the planned footsteps."""
        return self._sequence()[0]

    def _sequence(self) -> tuple[ContactSequence, FloatArray, FloatArray]:
        """Return the reference sequence and the weights v (start, end) of each phase.

        v is how far each phase waypoint moves when all unplaced footsteps move by one
        unit; the builders are linear in the positions, so a unit shift measures it.
        """
        if self._sequence_cache is None or self._sequence_cache[0] != self._placed:
            footsteps = tuple(
                f.moved_to(self._footholds[i]) if i < self._placed else f
                for i, f in enumerate(self.planned)
            )
            sequence = self.gait.sequence(footsteps)
            unit = np.array([1.0, 0.0, 0.0])
            shifted = self.gait.sequence(
                tuple(
                    f if i < self._placed else f.moved_to(f.position + unit)
                    for i, f in enumerate(footsteps)
                )
            )
            v_start = np.array(
                [
                    (s.ecmp_start - p.ecmp_start)[0]
                    for p, s in zip(sequence.phases, shifted.phases, strict=True)
                ]
            )
            v_end = np.array(
                [
                    (s.ecmp_end - p.ecmp_end)[0]
                    for p, s in zip(sequence.phases, shifted.phases, strict=True)
                ]
            )
            self._sequence_cache = (self._placed, sequence, v_start, v_end)
        return self._sequence_cache[1:]

    def _place_footsteps(self, t: float) -> None:
        placed = self._placed
        while self._landing_due(t):
            pending = self._tick.snapshot  # the target the foot would have landed on
            if pending is not None and not self._next_fixed:
                time, x, xd, force_estimate = pending
                self._adjust_point_foot(time, ComState(x, xd), force_estimate, self.sequence())
            self._tick.restart_adjustments()
            self._placed += 1
            self._next_fixed = False
        if self._placed != placed:
            self._update_tick_events()

    def _update_tick_events(self) -> None:
        """Tell the compiled tick when the next footstep is placed and whether it may move."""
        more = self._placed < len(self.planned)
        self._tick.set_next_placement(
            self.planned[self._placed].touchdown_time if more else math.inf
        )
        self._tick.set_adjusting(
            more
            and not self._next_fixed
            and self.parameters.step_adjustment is StepAdjustment.POINT_FOOT
        )

    def update(
        self,
        t: float,
        com: ComState,
        applied_external_force: npt.ArrayLike | None = None,
    ) -> CentroidalCommand:
        """Return the command for time ``t`` [s] and the measured CoM state.

        Parameters
        ----------
        applied_external_force
            The external (contact) force [N] actually applied since the previous update,
            for the observer; default: the previous command's force.
        """
        time = as_scalar(t, "t")
        p = self.parameters
        x, xd = com.position, com.velocity
        last = self._tick.last_time
        if last is not None and not time > last:
            raise InvalidInputError(f"update times must increase, got {time} after {last}")
        applied = (  # the core checks it
            self._tick.last_force if applied_external_force is None else applied_external_force
        )
        if self._phase is None or not time < self._phase_end or self._landing_due(time):
            self._place_footsteps(time)
            self._phase = self._phase_at(time)
        sequence, v_start, v_end, k = self._phase
        force, rows = self._tick.tick(time, x, xd, applied)
        diagnostics = dict(zip(DIAGNOSTICS, rows, strict=True))
        force_estimate = diagnostics["force_estimate"]
        if self._placed < len(self.planned) and not self._next_fixed:
            if p.step_adjustment is StepAdjustment.OFFSET:
                dcm_error = diagnostics["dcm"] - diagnostics["dcm_ref"]
                self._adjust_by_offset(dcm_error, k, sequence, v_start, v_end)
            elif self._tick.adjustment_due and self.targets_every_tick:
                self._adjust_point_foot(time, com, force_estimate, sequence)
        return CentroidalCommand(
            external_force=force,
            support=sequence.phases[k].support,
            footholds=self._footholds,
            phase=k,
            force_estimate=force_estimate if p.leaning else None,
            diagnostics=diagnostics,
        )

    def _phase_at(self, t: float) -> tuple[ContactSequence, FloatArray, FloatArray, int]:
        """Return the sequence, its weights (:meth:`_sequence`) and the phase index at ``t``.

        Hands the compiled tick the phase's constants, and keeps when the phase ends: all of
        it holds until then or the next footstep's touch-down (:meth:`_landing_due`).
        """
        sequence, v_start, v_end = self._sequence()
        k = sequence.phase_index(t)
        constants = self.planner.phase_constants(sequence, k)
        starts = sequence.phases
        end = math.inf if k + 1 == len(starts) else starts[k + 1].start_time
        if constants is not self._tick_phase:
            self._tick.set_phase(constants.core, -math.inf if k == 0 else starts[k].start_time, end)
            self._tick_phase = constants
        self._phase_end = end
        return sequence, v_start, v_end, k

    def _landing_due(self, t: float) -> bool:
        """Return whether the next footstep to be placed has touched down by ``t`` [s]."""
        return (
            self._placed < len(self.planned)
            and self.planned[self._placed].touchdown_time <= t + 1e-9
        )

    def _set_next_target(self, target: FloatArray) -> None:
        """Move the next footstep's target, capped at ``max_adjustment`` from the plan."""
        planned = self.planned[self._placed].position
        offset = target[:2] - planned[:2]
        distance = float(np.linalg.norm(offset))
        if distance > self.parameters.max_adjustment:
            offset *= self.parameters.max_adjustment / distance
        x, y = planned[0] + offset[0], planned[1] + offset[1]
        z = planned[2] if self.terrain is None else self.terrain.height_at(x, y)
        self._set_foothold(np.array([x, y, z]))

    def _set_foothold(self, position: FloatArray) -> None:
        """Put the next footstep's foothold at ``position`` [m] in a new array of footholds.

        Commands share the array of their tick (read-only), so it is never changed in place.
        """
        footholds = self._footholds.copy()
        footholds[self._placed] = position
        footholds.flags.writeable = False
        self._footholds = footholds

    def _adjust_by_offset(
        self,
        dcm_error: FloatArray,
        k: int,
        sequence: ContactSequence,
        v_start: FloatArray,
        v_end: FloatArray,
    ) -> None:
        """Step adjustment (5.64)–(5.67) of all unplaced footsteps by one offset.

        ``dcm_error`` is Δξ = ξ − ξ_ref,1 [m] in phase ``k``.
        """
        phases = self.planner.previewed_phases(sequence, k)
        n = len(phases)
        affected = np.nonzero((v_start[k : k + n] > 0.0) | (v_end[k : k + n] > 0.0))[0]
        if affected.size == 0:
            return
        alpha = adjustment_gains(phases, v_start[k : k + n], v_end[k : k + n], self.planner.b)
        offset = step_adjustment(dcm_error, float(alpha[affected[0]]))  # (5.67)
        self._set_next_target(self.planned[self._placed].position + offset)

    def _adjust_point_foot(
        self, t: float, com: ComState, force_estimate: FloatArray, sequence: ContactSequence
    ) -> None:
        """Point-foot step adjustment of Fig. 5.10: predict, find the ideal VRP, intersect."""
        p = self.parameters
        touchdown = self.planned[self._placed].touchdown_time
        b, m = self.planner.b, p.mass
        x, xd = com.position.copy(), com.velocity.copy()
        stance = self._footholds[sequence.phases[sequence.phase_index(t)].support[0]]
        tau = t
        while tau < touchdown - 1e-9:
            h = min(p.prediction_step, touchdown - tau)
            reference = self.planner.reference(sequence, tau)
            command = self.tracker.track(
                x, x + b * xd, reference, force_estimate if p.leaning else None
            )
            leg = point_foot_leg_force(command.external_force, x, stance)  # (5.87)
            acceleration = (leg + force_estimate) / m + gravity_force(1.0)
            x = x + h * xd + 0.5 * h**2 * acceleration
            xd = xd + h * acceleration
            tau += h
        next_phase = sequence.phase_index(touchdown)
        phases = self.planner.previewed_phases(sequence, next_phase)
        final_dcm = self.planner.boundary_dcms(phases, next_phase)[1][0]
        ground = self.terrain or FlatTerrain(float(self.planned[self._placed].position[2]))
        shift = lean_offset(force_estimate if p.leaning else None, b, m)
        try:
            target = point_foot_target(
                x, x + b * xd, final_dcm, phases[0].duration, b, p.dz_vrp, ground, shift
            )
        except InvalidInputError:
            return  # the ideal eCMP is not below the CoM: keep the current target
        self._set_next_target(target)
