"""Walk-to-run and run-to-walk on the reduced model (beyond the thesis).

The walker starts with the DCM controller, hands over to BID running at the touch-down of
one of its footsteps, and takes over again from the runner at a running touch-down. Both
hand-overs happen on a foot that stands: the running controller begins its stance on the
walker's foot (:meth:`~footfall.running.RunningController.begin_stance`), and the new
walking plan starts on the runner's foot, with point-foot step adjustment absorbing the
mismatch between the running state and the walking plan. :class:`GaitTransitionController`
numbers the footholds of all three controllers in one sequence, so a simulator sees one
controller.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from footfall._typing import FloatArray
from footfall.centroidal import CentroidalCommand, ComState
from footfall.footsteps import Footstep, PointFootGait, Side, straight_walk
from footfall.running.controller import RunningController, RunningParameters, RunningPhase
from footfall.running.reference import Joystick
from footfall.walking import StepAdjustment, WalkingController, WalkingParameters


class Mode(str, Enum):
    """Which controller drives."""

    WALK = "walk"
    RUN = "run"
    WALK_AGAIN = "walk-again"


@dataclass(frozen=True)
class TransitionPlan:
    """Walk, run, walk: model, gaits and switching times.

    Attributes
    ----------
    mass
        m [kg] of the point mass.
    walk_steps
        Footsteps of the first walk; the run starts at the touch-down of the last one.
    step_length, step_width, step_duration
        Walking steps [m], [m], [s].
    dz_vrp
        Δz_vrp of the walker [m].
    run_speed
        Running speed [m/s], reached by a ramp of ``ramp_time`` [s].
    run_time
        How long to run [s] before slowing down to walk again.
    running
        The BID runner's parameters.
    walk_again_steps
        Footsteps of the final walk, which comes to rest.
    """

    mass: float
    dz_vrp: float
    walk_steps: int
    step_length: float
    step_width: float
    step_duration: float
    run_speed: float
    ramp_time: float
    run_time: float
    running: RunningParameters
    walk_again_steps: int


class GaitTransitionController:
    """Walks, runs and walks again, keeping one numbering of the footholds."""

    def __init__(self, plan: TransitionPlan) -> None:
        self.plan = plan
        self.walking_parameters = WalkingParameters(
            plan.mass,
            plan.dz_vrp,
            leaning=False,
            step_adjustment=StepAdjustment.POINT_FOOT,
            max_adjustment=1.0,
        )
        # The plan goes on past the hand-over, so the walker is still at speed there.
        self.walk_plan = straight_walk(
            plan.walk_steps + 2,  # + 2 steps, + 3 footsteps (turning_walk)
            plan.step_length,
            plan.step_width,
            plan.step_duration,
        )
        self.walker = WalkingController(
            self.walk_plan, PointFootGait(plan.step_duration), self.walking_parameters
        )
        self.runner: RunningController | None = None
        self.walker_again: WalkingController | None = None
        self.mode = Mode.WALK
        self.offset = 0  # global index of the active controller's foothold 0
        self.prefix = np.zeros((0, 3))  # global footholds placed before it
        self.switch_times: list[float] = []

    def initial_state(self) -> ComState:
        """Return the walker's start: at rest on its first DCM reference."""
        reference = self.walker.planner.reference(self.walker.sequence(), 0.0)
        return ComState(reference.dcm, np.zeros(3))

    def update(self, t: float, com: ComState, applied: FloatArray) -> CentroidalCommand:
        """Return the active controller's command, with footholds numbered globally."""
        self._switch(t, com)
        if self.mode is Mode.RUN:
            assert self.runner is not None
            command = self.runner.update(t, com)
        else:
            walker = self.walker if self.mode is Mode.WALK else self.walker_again
            assert walker is not None
            command = walker.update(t, com, applied)
        return CentroidalCommand(
            external_force=command.external_force,
            support=tuple(self.offset + i for i in command.support),
            footholds=np.vstack((self.prefix, command.footholds)),
            phase=self.offset + command.phase,
            diagnostics={**command.diagnostics, "mode": np.array([list(Mode).index(self.mode)])},
        )

    def _switch(self, t: float, com: ComState) -> None:
        s = self.plan
        last = s.walk_steps
        if self.mode is Mode.WALK and t >= self.walk_plan[last].touchdown_time - 1e-9:
            foot = self.walker.footholds[last]
            speed = float(com.velocity[0])
            joystick = Joystick(
                [
                    t,
                    t + s.ramp_time,
                    t + s.ramp_time + s.run_time,
                    t + 2 * s.ramp_time + s.run_time,
                ],
                [speed, s.run_speed, s.run_speed, speed],
                lateral_offset=0.5 * s.step_width,
                start=(float(com.position[0]), 0.0, 0.0),  # the walk's centreline
                first_side=self.walk_plan[last].side,
            )
            self.runner = RunningController(joystick, s.running)
            self.runner.begin_stance(t, com, foot)
            self.prefix = self.walker.footholds[:last]
            self.offset = last
            self.mode = Mode.RUN
            self.switch_times.append(t)
        elif (
            self.mode is Mode.RUN
            and self.runner is not None
            and self.runner.phase is RunningPhase.FLIGHT
            and t >= self.switch_times[0] + 2 * s.ramp_time + s.run_time
            and self._runner_touches_down(com)
        ):
            self._start_walking_again(t, com)

    def _runner_touches_down(self, com: ComState) -> bool:
        assert self.runner is not None
        return bool(com.position[2] < self.runner.touchdown_height and com.velocity[2] < 0.0)

    def _start_walking_again(self, t: float, com: ComState) -> None:
        s = self.plan
        assert self.runner is not None
        self.runner.update(t, com)  # touches down on its current target
        foot = self.runner.placed[-1]
        side = Side.LEFT if self.runner.stance_index % 2 == 0 else Side.RIGHT
        if isinstance(self.runner.reference, Joystick):
            side = self.runner.reference.foothold(self.runner.stance_index, t).side
        speed = max(float(com.velocity[0]), s.step_length / s.step_duration)
        footsteps = [Footstep(foot, side, t)]
        x = float(foot[0])
        for k in range(1, s.walk_again_steps + 1):
            fraction = 1.0 - k / (s.walk_again_steps + 1)
            length = (
                0.0 if k == s.walk_again_steps else max(speed * s.step_duration * fraction, 0.1)
            )
            x += length
            side = side.other
            y = 0.5 * s.step_width * side.lateral_sign
            footsteps.append(Footstep(np.array([x, y, 0.0]), side, t + k * s.step_duration))
        self.walker_again = WalkingController(
            tuple(footsteps),
            PointFootGait(s.step_duration),
            self.walking_parameters,
            initial_velocity=com.velocity,
        )
        self.prefix = np.vstack((self.prefix, np.array(self.runner.placed[:-1]).reshape(-1, 3)))
        self.offset = len(self.prefix)
        self.mode = Mode.WALK_AGAIN
        self.switch_times.append(t)
