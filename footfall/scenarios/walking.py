"""Point-mass walking scenarios (``kind = "walking"``, the default kind).

A scenario file has the tables ``[model]``, ``[terrain]``, ``[plan]``, ``[gait]``,
``[control]`` (read by :func:`~footfall.scenarios.common.walking_parameters_from`) and an
array ``[[perturbation]]``; see the built-in files in ``footfall/scenarios/data`` for every
key. :class:`WalkingScenario` reads one (refusing unknown keys) and simulates it in the
point-mass simulator.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from footfall.centroidal import ComState
from footfall.footsteps import Footstep, Gait, Terrain
from footfall.report import plot_walking
from footfall.scenarios.common import (
    gait_from,
    perturbations_from,
    plan_from,
    planned_steps,
    recovery_steps,
    steps_landed,
    terrain_from,
    walking_parameters_from,
)
from footfall.scenarios.experiment import (
    PLAIN,
    ExperimentResult,
    PerturbedExperiment,
    Run,
    RunOptions,
    ScenarioFile,
)
from footfall.scenarios.push_envelope import step_moments
from footfall.sim import FallCriteria, Perturbation
from footfall.sim.perturbations import last_perturbation_time
from footfall.sim.point_mass import simulate_point_mass
from footfall.walking import WalkingController, WalkingParameters


@dataclass(frozen=True)
class WalkingScenario(PerturbedExperiment):
    """A point-mass walking experiment, as read from a scenario file."""

    kind = "walking"

    terrain: Terrain
    footsteps: tuple[Footstep, ...]
    gait: Gait
    parameters: WalkingParameters
    perturbations: tuple[Perturbation, ...]
    dt: float

    @classmethod
    def load(cls, file: ScenarioFile, robot: str | None) -> WalkingScenario:
        """Read the tables of a point-mass walking scenario."""
        root = file.root
        terrain = terrain_from(root.table("terrain"), file.folder)
        footsteps = plan_from(root.table("plan"), terrain)
        gait = gait_from(root.table("gait"))
        model, control = root.table("model"), root.table("control")
        base = WalkingParameters(mass=model.get("mass", float), dz_vrp=model.get("dz_vrp", float))
        parameters = walking_parameters_from(control, base)
        model.finish()
        control.finish()
        return cls(
            *file.header(),
            terrain=terrain,
            footsteps=footsteps,
            gait=gait,
            parameters=parameters,
            perturbations=perturbations_from(root.get("perturbation", list, [])),
            duration=root.get("duration", float, gait.sequence(footsteps).end_time),
            dt=root.get("dt", float, 1e-3),
        )

    @property
    def mass(self) -> float:
        """Return the point mass [kg]."""
        return self.parameters.mass

    def push_moments(self, step: int | None, phases: Sequence[str] | None) -> dict[str, float]:
        """Return the step phases' times in footstep ``step``'s stance (default the middle one)."""
        return step_moments(self.footsteps, step, phases, self.gait.double_support)

    def summary(self) -> str:
        """Return the steps, duration, rate and perturbations of the run."""
        return (
            f"{planned_steps(self.footsteps)} steps and a closing one, {self.duration:g} s at "
            f"{1.0 / self.dt:g} Hz, "
            f"{len(self.perturbations)} perturbation(s)"
        )

    def run(self, options: RunOptions = PLAIN) -> ExperimentResult:
        """Simulate the scenario on the point-mass model and compute its metrics."""
        p = self.parameters
        # The point mass's feet exist once they land: targets only where a foot lands on
        # them (the same footholds, see WalkingController).
        controller = WalkingController(
            self.footsteps, self.gait, p, self.terrain, targets_every_tick=False
        )
        start = controller.planner.reference(controller.sequence(), 0.0)
        initial = ComState(start.dcm, np.zeros(3))  # at rest on the DCM: no initial error
        log = simulate_point_mass(
            controller,
            initial,
            p.mass,
            self.terrain,
            self.duration,
            self.perturbations,
            self.dt,
            falls=FallCriteria(min_height=0.35 * p.dz_vrp, max_leg_length=2.0 * p.dz_vrp),
            progress=options.progress,
        )
        series = log.arrays()
        b = controller.planner.b
        series["ecmp_realised"] = series["com"] - b**2 / p.mass * series["applied_force"]  # (5.27)
        # Against the reference the robot should track: shifted by (5.79) when leaning.
        error = np.linalg.norm(series["dcm"] - series["dcm_target"], axis=1)
        planned = np.array([f.position for f in self.footsteps])
        touchdowns = np.array([f.touchdown_time for f in self.footsteps])
        placed = series["footholds"].shape[0]
        foothold_error = np.linalg.norm(series["footholds"] - planned[:placed], axis=1)
        series["planned_footholds"] = planned
        series["touchdown_times"] = touchdowns
        metrics = {
            "fell": log.fell,
            "duration_s": float(series["time"][-1]),
            "dcm_error_rms_m": float(np.sqrt(np.mean(error**2))),
            "dcm_error_max_m": float(error.max()),
            "foothold_error_max_m": float(foothold_error.max()),
            "foothold_error_rms_m": float(np.sqrt(np.mean(foothold_error**2))),
            "recovery_steps": None  # a fallen robot has not recovered
            if log.fell
            else recovery_steps(
                touchdowns[:placed], foothold_error, last_perturbation_time(self.perturbations)
            ),
            "steps_taken": steps_landed(self.footsteps, placed),
            "force_estimate_final_n": [float(v) for v in series["force_estimate"][-1]],
        }
        return ExperimentResult(self, (Run(self.name, series, metrics),))

    def figures(self, result: ExperimentResult, out_dir: Path) -> list[Path]:
        """Draw Fig. 5.9-, 5.11- and 5.16-like plots of the run."""
        return plot_walking(result.log, self.name, self.terrain, out_dir)
