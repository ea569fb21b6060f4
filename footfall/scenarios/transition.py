"""Walk, run, walk on the point-mass model (``kind = "transition"``, beyond the thesis).

Tables ``[model]`` (``mass``, ``dz_vrp``), ``[walk]`` (steps before and after the run, their
length, width and duration) and ``[run]`` (speed, ramp and running time, and the BID
parameters read by :func:`~footfall.scenarios.common.running_parameters_from`). The
controller is :class:`~footfall.running.transition.GaitTransitionController`; one simulator,
the point-mass runner's (whose leg projection (6.46) equals the walker's (5.87)), carries
the whole run.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from footfall.footsteps import FlatTerrain
from footfall.report import save_figure
from footfall.running.transition import GaitTransitionController, TransitionPlan
from footfall.scenarios.common import running_parameters_from
from footfall.scenarios.experiment import (
    PLAIN,
    Experiment,
    ExperimentResult,
    Run,
    RunOptions,
    ScenarioFile,
)
from footfall.sim import FallCriteria
from footfall.sim.point_mass import simulate_point_mass


@dataclass(frozen=True)
class TransitionScenario(Experiment):
    """A walk → run → walk experiment: the plan and how long to simulate [s]."""

    kind = "transition"

    plan: TransitionPlan

    @classmethod
    def load(cls, file: ScenarioFile, robot: str | None) -> TransitionScenario:
        """Read the model, walk and run tables."""
        root = file.root
        model, walk, run = root.table("model"), root.table("walk"), root.table("run")
        mass = model.get("mass", float)
        plan = TransitionPlan(
            mass=mass,
            dz_vrp=model.get("dz_vrp", float),
            walk_steps=walk.get("steps", int),
            step_length=walk.get("step_length", float),
            step_width=walk.get("step_width", float),
            step_duration=walk.get("step_duration", float),
            run_speed=run.get("speed", float),
            ramp_time=run.get("ramp_time", float),
            run_time=run.get("duration", float),
            running=running_parameters_from(run, run, mass),
            walk_again_steps=walk.get("steps_after_run", int),
        )
        for table in (model, walk, run):
            table.finish()
        return cls(*file.header(), duration=root.get("duration", float), plan=plan)

    def summary(self) -> str:
        """Return the duration and rate."""
        return f"walk, run, walk: {self.duration:g} s at 1000 Hz"

    def run(self, options: RunOptions = PLAIN) -> ExperimentResult:
        """Simulate walk → run → walk and compute the metrics."""
        controller = GaitTransitionController(self.plan)
        log = simulate_point_mass(
            controller.update,
            controller.initial_state(),
            self.plan.mass,
            FlatTerrain(),
            self.duration,
            falls=FallCriteria(min_height=0.05, max_leg_length=2.0 * self.plan.dz_vrp),
            progress=options.progress,
        )
        series = log.arrays()
        feet = log.footholds
        steps = (
            np.linalg.norm(np.diff(feet[:, :2], axis=0), axis=1) if len(feet) > 1 else np.zeros(0)
        )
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
            "run_touchdown_height_m": self.plan.running.touchdown_height,
            "walk_dz_vrp_m": self.plan.dz_vrp,
        }
        return ExperimentResult(self, (Run(self.name, series, metrics),))

    def figures(self, result: ExperimentResult, out_dir: Path) -> list[Path]:
        """Plot speed, height and footholds."""
        return [plot_transition(result.log, self.name, out_dir)]


def plot_transition(log: Mapping[str, np.ndarray], name: str, out_dir: Path) -> Path:
    """Plot speed, height and footholds of a walk-run-walk run; return the PNG path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    t, mode = log["time"], log["mode"][:, 0]
    fig, (speed, height, top) = plt.subplots(3, 1, figsize=(10.0, 8.0))
    for value, colour, label in (
        (0, "tab:green", "walk"),
        (1, "tab:red", "run"),
        (2, "tab:blue", "walk again"),
    ):
        mask = mode == value
        speed.plot(
            t[mask], log["com_velocity"][mask, 0], ".", markersize=1.5, color=colour, label=label
        )
        height.plot(t[mask], log["com"][mask, 2], ".", markersize=1.5, color=colour)
    speed.set_ylabel("ẋ [m/s]")
    speed.legend(markerscale=8)
    height.set_ylabel("CoM height [m]")
    height.set_xlabel("time [s]")
    top.plot(log["com"][:, 0], log["com"][:, 1], linewidth=0.8, label="CoM")
    top.plot(log["footholds"][:, 0], log["footholds"][:, 1], "kx", label="footholds")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.legend()
    for ax in (speed, height, top):
        ax.grid(True, alpha=0.3)
    speed.set_title(f"{name}: DCM walking → BID running → DCM walking")
    return save_figure(fig, out_dir / "transition.png", 110)
