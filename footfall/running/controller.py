"""The BID running controller (thesis Ch. 6): state machine, feedback, force output.

Flight → stance when the CoM is below z_TD and falling; stance → flight after T_s
(Sec. 6.2). In flight the touch-down state is previewed by (6.7) and the first foothold is
the control variable of the targeting (6.42). At touch-down the stance plan is frozen; in
stance its force (6.44)–(6.45) is commanded while the take-off is predicted by (6.43) and
the next foothold becomes the control variable. Footholds keep their legs from crossing
(Fig. 6.7) — the previewed ones, and the first, (6.42)'s, against the foot placed before it
(the second then takes over the terminal constraint) — and active leg length control
(6.53) lowers touch-downs whose leg would be too long. With a
:class:`~footfall.running.reference.Joystick` and a
:class:`~footfall.running.gait.GaitDesign`, the gait follows the commanded speed
(6.47)–(6.52).

Between its events (touch-down, take-off, an impact re-plan, a flight leaving its
parabola) a tick is the compiled core's (``footfall._core.RunnerTick``: the stance force,
the flight's touch-down height); :meth:`RunningController.update` handles the events in
Python and calls it, and a point-mass simulator runs it alone
(:attr:`RunningController.compiled_ticks`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array, as_scalar
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY, GRAVITY_VECTOR, CentroidalCommand, ComState
from footfall.errors import InfeasibleGaitError, InvalidGainError, InvalidInputError
from footfall.math import time_vector
from footfall.running.flight import apex_height, ballistic_state
from footfall.running.gait import GaitDesign, GaitParameters, design_gait
from footfall.running.horizontal import ORDER
from footfall.running.reference import DesiredFoothold, FootholdReference, Joystick
from footfall.running.vertical import VerticalPlan


class RunningPhase(str, Enum):
    """Contact state of the runner."""

    FLIGHT = "flight"
    STANCE = "stance"


@dataclass(frozen=True)
class RunningParameters:
    """Model and design parameters of the BID controller.

    Attributes
    ----------
    mass
        m [kg].
    stance_time
        T_s [s].
    touchdown_height
        Δz_TD,des [m] above the floor.
    apex_height
        Δz_apex,des [m] above the floor.
    min_apex_clearance
        Δ_apex,TD,min [m] of the guard (6.8).
    preview
        N ≥ 2 previewed stances.
    cross_over_margin
        Least lateral distance [m] of a previewed foothold beyond its predecessor, on its
        side; None switches cross-over avoidance off.
    max_touchdown_leg
        l_leg,TD,max [m] for active leg length control (6.53); None for none.
    leg_length_iterations
        Iterations of (6.53).
    gait_design
        Derive T_s, Δz_TD,des, Δz_apex,des from the joystick speed (6.47)–(6.52).
    impact_replan
        Time [s] after a touch-down at which the vertical stance plan (6.22), (6.17) is
        planned once more, from the measured state, over the rest of the stance to the
        same apex: the landing impact of a whole-body robot gives the CoM momentum that
        the frozen plan, zero force at touch-down (6.9), does not know of. The new plan
        starts from zero force too, so the commanded vertical force drops to zero there
        and rises again. None: frozen at touch-down, as the thesis's point mass.
    preview_period
        Least time [s] between two previews of a runner that previews at every update
        (``preview_every_tick``, a whole-body robot): the flight's (its target (6.42) and
        touch-down time) and the stance's (the next foothold from the predicted take-off
        (6.43)). 0: every update. The first update of a flight or a stance previews
        whatever the period; the stance force is frozen at touch-down either way, so a
        period delays only the swing feet's targets.
    """

    mass: float
    stance_time: float = 0.25
    touchdown_height: float = 0.95
    apex_height: float = 1.0
    min_apex_clearance: float = 0.02
    preview: int = 3
    cross_over_margin: float | None = 0.05
    max_touchdown_leg: float | None = None
    leg_length_iterations: int = 3
    gait_design: GaitDesign | None = None
    impact_replan: float | None = None
    preview_period: float = 0.0

    def __post_init__(self) -> None:
        for name in ("mass", "stance_time", "touchdown_height", "min_apex_clearance"):
            if not getattr(self, name) > 0.0:
                raise InvalidGainError(f"{name} must be positive, got {getattr(self, name)}")
        if not self.apex_height > self.touchdown_height:
            raise InvalidInputError(
                f"apex_height ({self.apex_height} m) must lie above touchdown_height "
                f"({self.touchdown_height} m)"
            )
        if self.preview < 2:
            raise InvalidInputError(f"the BID preview needs N >= 2 stances, got {self.preview}")
        if not (math.isfinite(self.preview_period) and self.preview_period >= 0.0):
            raise InvalidGainError(
                f"preview_period must be finite and >= 0, got {self.preview_period} s"
            )
        if self.impact_replan is not None and not 0.0 < self.impact_replan < self.stance_time:
            raise InvalidGainError(
                f"impact_replan must lie inside the stance, got {self.impact_replan} s"
            )


@dataclass(frozen=True)
class _Plan:
    """A solved preview: its first stance, footholds (first = control variable), parameters."""

    vertical: VerticalPlan  # the first stance's
    feet: FloatArray  # (N, 3)
    parameters: FloatArray  # (2, N, 6): x and y
    touchdown_time: float  # [s] of the first stance


@dataclass(frozen=True)
class _FlightPlan:
    """A flight's plan with the state it was solved from, reused while the CoM stays on it."""

    time: float  # [s] the state's
    position: FloatArray  # [m]
    velocity: FloatArray  # [m/s]
    stance_index: int
    floor: float  # [m]
    plan: _Plan
    touchdown_height: float  # [m] of the coming touch-down

    def holds_at(self, t: float, x: FloatArray, v: FloatArray, index: int, floor: float) -> bool:
        """Return whether (t, x, v) lies on the flight the plan was solved from.

        Along a ballistic flight the touch-down state (6.7) and time do not change, and with
        them nothing the plan depends on (the flight's gait is the one at its take-off). The
        point-mass simulator integrates the flight
        exactly (to rounding, ~1e-13 m over a flight); any force on the CoM changes its
        velocity by far more than ``ON_FLIGHT`` within a tick (5e-5 N on 50 kg in 1 ms), and
        a whole-body robot's CoM, which never flies exactly ballistically, gets a new plan
        every tick as before.
        """
        if index != self.stance_index or floor != self.floor:
            return False
        expected = ballistic_state(self.position, self.velocity, t - self.time)
        return bool(
            np.abs(expected.position - x).max() < ON_FLIGHT
            and np.abs(expected.velocity - v).max() < ON_FLIGHT
        )


def _read_only(array: FloatArray) -> FloatArray:
    """Return ``array`` made read-only: commands of several ticks share it."""
    array.flags.writeable = False
    return array


DIAGNOSTICS = {
    "in_stance": slice(0, 1),  # 1 in stance, 0 in flight
    "stance_index": slice(1, 2),
    "target": slice(2, 5),  # the next foothold [m]
    "touchdown_height": slice(5, 6),  # [m] the CoM's at the coming touch-down
}
"""The rows of a running command's diagnostics in the compiled tick's, each an array."""

ON_FLIGHT = 1e-9
"""Largest difference [m], [m/s] of a state from the planned ballistic flight to reuse its plan."""


class RunningController:
    """BID running over a foothold reference.

    Parameters
    ----------
    reference
        Desired footholds: a list (stepping stones), a joystick or any
        :class:`~footfall.running.FootholdReference` (an object with only its ``foothold``
        method is asked as one).
    parameters
        Model and design parameters.
    touchdown_from_height
        Touch down when the CoM falls below the previewed touch-down height (the point mass's
        rule, Sec. 6.2); False: only when :meth:`touch_down` is called (a robot that senses
        its foot's contact).
    preview_every_tick
        Solve the preview at every update, so that the command's footholds always follow
        the measured state (a swing foot needs them). False, for a point-mass simulator
        whose feet only exist at touch-down: solve it only where the motion uses it — the
        target at a touch-down from the state of the tick before (as every tick would
        have), the stance plan at touch-down, the next floor at take-off, and in flight only
        with leg length control (6.53), whose touch-down height needs the preview. The
        motion is the same; the command's upcoming footholds are those of the last preview
        solved. Flight plans are reused along an unperturbed flight in both modes.
    """

    def __init__(
        self,
        reference: FootholdReference,
        parameters: RunningParameters,
        touchdown_from_height: bool = True,
        preview_every_tick: bool = True,
    ) -> None:
        self.reference = reference
        self.parameters = parameters
        self.touchdown_from_height = touchdown_from_height
        self.preview_every_tick = preview_every_tick
        self.phase = RunningPhase.FLIGHT
        self.stance_index = 0
        self.placed: list[FloatArray] = []
        self.target = reference.foothold(0, 0.0).position
        # The tick between events: the stance force, the flight's touch-down height, the
        # last state; no touch-down before the first preview (height −inf).
        self._tick = _core.RunnerTick(parameters.mass, GRAVITY_VECTOR, touchdown_from_height)
        self._preview = _core.BidPreview(
            parameters.preview,
            parameters.min_apex_clearance,
            parameters.cross_over_margin,
            parameters.max_touchdown_leg,
            parameters.leg_length_iterations,
            # A reference that does not derive from FootholdReference but has its foothold
            # method is asked as FootholdReference asks: at every previewed touch-down time.
            getattr(reference, "depends_on_time", True),
            GRAVITY,
        )
        self._stance_start = 0.0
        self._stance_plan: _Plan | None = None
        self._next_plan: _Plan | None = None
        self._flight: _FlightPlan | None = None
        self._placed_feet = np.zeros((0, 3))  # self.placed as one array
        self._stance_polynomial = np.zeros((2, ORDER + 1))  # CoM [m] of the stance, x and y
        self._vertical: VerticalPlan | None = None  # the stance's, from _vertical_start [s] on
        self._vertical_start = 0.0  # [s] into the stance
        self._apex = 0.0  # [m] the stance's flight aims at
        self._impact_pending = False  # the vertical plan is still the touch-down's
        self._placed_heading = 0.0  # [rad] of travel at the last placed foothold
        self._footholds = _read_only(self.target.reshape(1, 3).copy())  # placed, then previewed [m]
        self._takeoff: float | None = None  # [s] start of the current flight
        self._takeoff_gait: tuple[float, GaitParameters] | None = None  # (take-off, its gait)
        self._next_preview = -math.inf  # [s] of the next preview of an eager runner

    @property
    def touchdown_height(self) -> float:
        """The CoM height [m] below which the coming touch-down happens (−inf before a preview)."""
        return self._tick.touchdown_height

    @property
    def compiled_ticks(self) -> _core.RunnerTick | None:
        """The compiled tick that stands for :meth:`update` until its next event.

        For a point-mass simulator that runs the ticks between events itself
        (:func:`~footfall.sim.point_mass.simulate_point_mass`); None when the preview is
        solved every tick (``preview_every_tick``).
        """
        return None if self.preview_every_tick else self._tick

    @property
    def touchdown_time(self) -> float:
        """The previewed time [s] of the coming touch-down (NaN before a preview).

        In flight, this flight's; in stance, the one after the predicted take-off (6.43).
        """
        if self.phase is RunningPhase.STANCE:
            plan = self._next_plan
        else:
            plan = None if self._flight is None else self._flight.plan
        return math.nan if plan is None else plan.touchdown_time

    @property
    def stance_end_time(self) -> float:
        """The planned take-off time [s] of the current stance (NaN in flight)."""
        if self.phase is RunningPhase.FLIGHT:
            return math.nan
        return self._stance_start + self._stance_time()

    def gait(self, t: float) -> GaitParameters:
        """Return the gait parameters for a touch-down at ``t`` [s]."""
        p = self.parameters
        if p.gait_design is not None and isinstance(self.reference, Joystick):
            return design_gait(self.reference.speed(t), p.gait_design)
        flight = math.sqrt(8.0 * (p.apex_height - p.touchdown_height) / 9.81)
        return GaitParameters(p.touchdown_height, p.apex_height, p.stance_time, flight)

    def _flight_gait(self, takeoff: float) -> GaitParameters:
        """Return :meth:`gait` at the take-off [s] of the current flight, found once per flight."""
        if self._takeoff_gait is None or self._takeoff_gait[0] != takeoff:
            self._takeoff_gait = (takeoff, self.gait(takeoff))
        return self._takeoff_gait[1]

    # -- planning ---------------------------------------------------------------------------

    def _plan(
        self,
        t: float,
        position: FloatArray,
        velocity: FloatArray,
        first: int,
        floor: float,
        touchdown: FloatArray | None = None,
        gait_time: float | None = None,
    ) -> tuple[_Plan, float]:
        """Solve the preview from a flight state, or at touch-down on the foot ``touchdown``.

        The desired touch-down height is the gait's at ``gait_time`` [s] (default ``t``): a
        flight keeps the one of its take-off, as the stance before it previewed.

        In flight, the first touch-down happens at z_floor + Δz_TD,1 with Δz_TD,1 limited by
        the guard (6.8); the first foothold is the control variable (6.42), kept on its side
        of the foot placed before it (Fig. 6.7). With active leg length control, (6.53)
        lowers every touch-down height, the first included, until the previewed touch-down
        legs fit. The compiled core solves it (``footfall._core.BidPreview``), asking the
        reference for each foothold once and the gait for each touch-down's parameters.
        Returns the plan and the first touch-down height [m].
        """
        placed = self.placed[-1] if self.placed else None
        coefficients, stance_time, null, feet, parameters, touchdown_time, height = (
            self._preview.plan(
                t,
                position,
                velocity,
                first,
                floor,
                touchdown,
                t if gait_time is None else gait_time,
                placed,
                self._placed_heading,
                self._asked_footholds(),
                self.gait,
            )
        )
        vertical = VerticalPlan(coefficients, stance_time, null)
        return _Plan(vertical, feet, parameters, touchdown_time), height

    def _asked_footholds(self) -> Callable[[int, float], DesiredFoothold] | _core.JoystickFootholds:
        """Return what the preview asks for footholds (the reference's own, compiled or not)."""
        ask = getattr(self.reference, "preview_footholds", None)
        return self.reference.foothold if ask is None else ask()

    def _flight_plan(self, t: float, x: FloatArray, v: FloatArray) -> tuple[_Plan, float]:
        """Return the flight plan from (t, x, v) and its touch-down height [m].

        The last one is reused while the state stays on its flight.
        """
        floor = float(self.target[2])
        cached = self._flight
        if cached is None or not cached.holds_at(t, x, v, self.stance_index, floor):
            plan, height = self._plan(t, x, v, self.stance_index, floor, gait_time=self._takeoff)
            cached = _FlightPlan(t, x.copy(), v.copy(), self.stance_index, floor, plan, height)
            self._flight = cached
            self._set_upcoming(plan.feet)
        return cached.plan, cached.touchdown_height

    # -- control --------------------------------------------------------------------------

    def update(
        self, t: float, com: ComState, applied_external_force: npt.ArrayLike | None = None
    ) -> CentroidalCommand:
        """Return the command at time ``t`` [s] for the measured CoM state.

        ``applied_external_force`` is not used (BID running has no disturbance observer);
        it makes the runner a point-mass simulator's controller as the walker is.
        """
        time = as_scalar(t, "t")
        x, v = com.position, com.velocity
        eager = self.preview_every_tick
        tick = self._tick
        previous = None if eager else tick.previous  # the last tick's (t, x, v)
        if self.phase is RunningPhase.STANCE and time - self._stance_start >= self._stance_time():
            if previous is not None:
                self._predict_next(*previous)  # as the last stance tick would have
            self.phase = RunningPhase.FLIGHT
            self.stance_index += 1
            self._takeoff = time
            self._next_preview = -math.inf  # the flight's first update previews
            tick.set_touchdown_height(-math.inf)  # no touch-down before this flight's preview
            if self._next_plan is not None:
                self.target = self._next_plan.feet[0]
        if (
            self.touchdown_from_height
            and self.phase is RunningPhase.FLIGHT
            and x[2] < tick.touchdown_height
            and v[2] < 0.0
        ):
            if previous is not None:
                self.target = self._flight_plan(*previous)[0].feet[0]  # as the last tick
            self._touch_down(time, x, v)
        preview = eager and time >= self._next_preview
        if preview:
            self._next_preview = time + self.parameters.preview_period
        if self.phase is RunningPhase.FLIGHT:
            if self._takeoff is None:
                self._takeoff = time  # the run starts in flight
            # An eager runner between previews keeps the last one's target and touch-down height.
            if preview or (not eager and self.parameters.max_touchdown_leg is not None):
                plan, height = self._flight_plan(time, x, v)
                self.target = plan.feet[0]
                flight = self._flight
                assert flight is not None
                tick.hold_flight(height, flight.time, flight.position, flight.velocity, ON_FLIGHT)
            elif not eager:  # the guarded touch-down height (6.8) needs no preview
                tick.begin_guarded_flight(
                    float(self.target[2]),
                    self._flight_gait(self._takeoff).touchdown_height,
                    self.parameters.min_apex_clearance,
                )
        else:
            self._replan_after_impact(time, float(x[2]), float(v[2]))
            if preview:
                self._predict_next(time, x, v)
        tick.show(float(self.stance_index), self._footholds[len(self.placed)])
        force, diagnostics = tick.tick(time, x, v)
        in_stance = self.phase is RunningPhase.STANCE
        return CentroidalCommand(
            external_force=force,
            support=(self.stance_index,) if in_stance else (),
            footholds=self._footholds,
            phase=self.stance_index,
            diagnostics={name: diagnostics[rows] for name, rows in DIAGNOSTICS.items()},
        )

    def _set_upcoming(self, feet: FloatArray) -> None:
        """Take the footholds [m] of the preview just solved, shape (n, 3), for the command."""
        self._footholds = _read_only(np.concatenate((self._placed_feet, feet)))

    def touch_down(self, t: float, com: ComState, foot: npt.ArrayLike | None = None) -> None:
        """Begin the stance now, at ``t`` [s], on ``foot`` [m] (default: the current target).

        For a robot that senses its contacts: an early or late touch-down freezes the stance
        plan from the state it happens in, and ``foot`` is where the foot actually landed.

        Raises
        ------
        InvalidInputError
            The runner is in stance already.
        """
        if self.phase is RunningPhase.STANCE:
            raise InvalidInputError(f"touch_down at {t} s: stance {self.stance_index} goes on")
        if foot is not None:
            self.target = as_array(foot, "foot", (3,))
        self._touch_down(as_scalar(t, "t"), com.position, com.velocity)

    def begin_stance(self, t: float, com: ComState, foot: FloatArray) -> None:
        """Take over a robot that stands on ``foot`` [m] at ``t`` [s]: stance 0 starts now.

        Used to switch from walking to running at a touch-down of the walker.
        """
        self.stance_index = 0
        self.placed = []
        self._placed_feet = np.zeros((0, 3))
        self.target = np.array(foot, dtype=np.float64)
        self._touch_down(as_scalar(t, "t"), com.position, com.velocity)

    def _stance_time(self) -> float:
        assert self._stance_plan is not None
        return self._stance_plan.vertical.stance_time

    def _touch_down(self, t: float, x: FloatArray, v: FloatArray) -> None:
        """Place the foot at its target and freeze the stance plan from the actual state."""
        foot = self.target.copy()
        self.placed.append(foot)
        self._placed_feet = np.array(self.placed)
        self._placed_heading = self.reference.foothold(self.stance_index, t).heading
        plan = self._plan(t, x, v, self.stance_index, float(foot[2]), foot)[0]
        self._stance_plan = plan
        self._stance_polynomial = plan.parameters[:, 0]  # [x; y] (2, 6)
        self._vertical = plan.vertical
        self._vertical_start = 0.0
        self._apex = apex_height(*self._vertical.takeoff())
        self._impact_pending = self.parameters.impact_replan is not None
        self._set_upcoming(plan.feet[1:])
        self._stance_start = t
        self.phase = RunningPhase.STANCE
        self._next_preview = -math.inf  # the stance's first update previews
        self._tick.begin_stance(
            t,
            self._stance_time(),
            self._stance_polynomial,
            self._vertical.coefficients,
            0.0,
            self.parameters.impact_replan,
        )

    def _replan_after_impact(self, t: float, z: float, vz: float) -> None:
        """Plan the vertical (6.22), (6.17) again from (z [m], ż [m/s]) at ``t`` [s], once.

        At ``impact_replan`` into the stance, over the rest of it, to the apex the stance
        was planned for; a state that cannot reach it rising keeps the touch-down's plan.
        """
        delay = self.parameters.impact_replan
        t_s = t - self._stance_start
        if not self._impact_pending or delay is None or t_s < delay:
            return
        self._impact_pending = False
        try:
            self._vertical = VerticalPlan.through(z, vz, self._stance_time() - t_s, self._apex)
            self._vertical_start = t_s
        except InfeasibleGaitError:
            pass  # the touch-down's plan goes on
        assert self._vertical is not None
        self._tick.set_vertical(self._vertical.coefficients, self._vertical_start)

    def _predict_next(self, t: float, x: FloatArray, v: FloatArray) -> None:
        """Predict the take-off by (6.43) and solve the next preview."""
        plan = self._stance_plan
        assert plan is not None
        t_s, T = t - self._stance_start, self._stance_time()
        vertical = self._vertical
        assert vertical is not None
        t_z, T_z = t_s - self._vertical_start, T - self._vertical_start  # on its own clock
        rows = (
            time_vector(T, ORDER, 0) - time_vector(t_s, ORDER, 0),
            time_vector(T, ORDER, 1) - time_vector(t_s, ORDER, 1),
        )
        takeoff_x = np.array(
            [
                x[0] + rows[0] @ plan.parameters[0, 0],
                x[1] + rows[0] @ plan.parameters[1, 0],
                x[2] + vertical.evaluate(T_z) - vertical.evaluate(t_z),
            ]
        )  # (6.43), feedback + preview
        takeoff_v = np.array(
            [
                v[0] + rows[1] @ plan.parameters[0, 0],
                v[1] + rows[1] @ plan.parameters[1, 0],
                v[2] + vertical.evaluate(T_z, 1) - vertical.evaluate(t_z, 1),
            ]
        )
        self._next_plan = self._plan(
            t + (T - t_s), takeoff_x, takeoff_v, self.stance_index + 1, float(plan.feet[1, 2])
        )[0]
        self._set_upcoming(self._next_plan.feet)
