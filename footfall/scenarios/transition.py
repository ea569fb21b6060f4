"""Walk-to-run and run-to-walk on the point-mass model (beyond the thesis).

The walker starts with the DCM controller, hands over to BID running at the touch-down of
one of its footsteps, and takes over again from the runner at a running touch-down. Both
hand-overs happen on a foot that stands: the running controller begins its stance on the
walker's foot (:meth:`~footfall.running.RunningController.begin_stance`), and the new
walking plan starts on the runner's foot, with point-foot step adjustment absorbing the
mismatch between the running state and the walking plan. One simulator, the point-mass
runner's (whose leg projection (6.46) equals the walker's (5.87)), carries the whole run.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.centroidal import CentroidalCommand, ComState
from footfall.footsteps import FlatTerrain, Footstep, PointFootGait, Side, straight_walk
from footfall.running import Joystick, RunningController, RunningParameters, RunningPhase
from footfall.scenarios.common import open_scenario, scenario_errors
from footfall.sim import FallCriteria
from footfall.sim.point_mass import simulate_point_mass
from footfall.walking import StepAdjustment, WalkingController, WalkingParameters


class Mode(str, Enum):
    """Which controller drives."""

    WALK = "walk"
    RUN = "run"
    WALK_AGAIN = "walk-again"


@dataclass(frozen=True)
class TransitionScenario:
    """Walk, run, walk: model, gaits and switching times.

    Attributes
    ----------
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
    walk_again_steps
        Footsteps of the final walk, which comes to rest.
    """

    name: str
    description: str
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
    duration: float


def load_transition_scenario(source: str | Path) -> TransitionScenario:
    """Read a ``kind = "transition"`` scenario by built-in name or path."""
    root, _ = open_scenario(source, "transition")
    with scenario_errors(source):
        model, walk, run = root.table("model"), root.table("walk"), root.table("run")
        mass = model.get("mass", float)
        scenario = TransitionScenario(
            name=root.get("name", str, Path(str(source)).stem),
            description=root.get("description", str, ""),
            mass=mass,
            dz_vrp=model.get("dz_vrp", float),
            walk_steps=walk.get("steps", int),
            step_length=walk.get("step_length", float),
            step_width=walk.get("step_width", float),
            step_duration=walk.get("step_duration", float),
            run_speed=run.get("speed", float),
            ramp_time=run.get("ramp_time", float),
            run_time=run.get("duration", float),
            running=RunningParameters(
                mass,
                stance_time=run.get("stance_time", float),
                touchdown_height=run.get("touchdown_height", float),
                apex_height=run.get("apex_height", float),
                preview=run.get("preview", int, 4),
            ),
            walk_again_steps=walk.get("steps_after_run", int),
            duration=root.get("duration", float),
        )
        for table in (model, walk, run, root):
            table.finish()
    return scenario


class GaitTransitionController:
    """Walks, runs and walks again, keeping one numbering of the footholds."""

    def __init__(self, scenario: TransitionScenario) -> None:
        self.scenario = scenario
        self.walking_parameters = WalkingParameters(
            scenario.mass,
            scenario.dz_vrp,
            leaning=False,
            step_adjustment=StepAdjustment.POINT_FOOT,
            max_adjustment=1.0,
        )
        # The plan goes on past the hand-over, so the walker is still at speed there.
        self.walk_plan = straight_walk(
            scenario.walk_steps + 4,
            scenario.step_length,
            scenario.step_width,
            scenario.step_duration,
        )
        self.walker = WalkingController(
            self.walk_plan, PointFootGait(scenario.step_duration), self.walking_parameters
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
        s = self.scenario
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
        s = self.scenario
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


def run_transition_scenario(
    scenario: TransitionScenario, progress: Callable[[float], None] | None = None
) -> tuple[dict[str, FloatArray], dict[str, Any]]:
    """Simulate walk → run → walk; return the log and the metrics."""
    controller = GaitTransitionController(scenario)
    log = simulate_point_mass(
        controller.update,
        controller.initial_state(),
        scenario.mass,
        FlatTerrain(),
        scenario.duration,
        falls=FallCriteria(min_height=0.05, max_leg_length=2.0 * scenario.dz_vrp),
        progress=progress,
    )
    series = log.arrays()
    feet = log.footholds
    steps = np.linalg.norm(np.diff(feet[:, :2], axis=0), axis=1) if len(feet) > 1 else np.zeros(0)
    lateral = np.diff(feet[:, 1]) if len(feet) > 1 else np.zeros(0)
    alternating = (
        np.sign(lateral[0]) * (-1.0) ** np.arange(lateral.size) if lateral.size else lateral
    )
    speed = series["com_velocity"][:, 0]
    mode = series["mode"][:, 0]
    metrics: dict[str, Any] = {
        "fell": log.fell,
        "fall_reason": log.fall_reason or None,
        "duration_s": float(series["time"][-1]),
        "switch_times_s": controller.switch_times,
        "steps_taken": len(feet),
        "max_run_speed_mps": float(speed[mode == 1].max()) if np.any(mode == 1) else None,
        "final_speed_mps": float(abs(speed[-1])),
        "max_step_m": float(steps.max()) if steps.size else None,
        # Continuity of the footholds: left and right alternate across the whole run; the
        # margin is the least lateral step to the correct side (negative: a foot crossed).
        "min_lateral_margin_m": float(np.min(lateral * alternating)) if lateral.size else None,
        "run_touchdown_height_m": scenario.running.touchdown_height,
        "walk_dz_vrp_m": scenario.dz_vrp,
    }
    return series, metrics
