"""Point-mass walking scenarios: TOML files naming model, terrain, plan, gains, perturbations.

A scenario file has the tables ``[model]``, ``[terrain]``, ``[plan]``, ``[gait]``,
``[control]`` and an array ``[[perturbation]]``; see the built-in files in
``footfall/scenarios/data`` for every key. :func:`load_walking_scenario` reads one (by
built-in name or path) and refuses unknown keys; :func:`run_walking_scenario` simulates it
in the point-mass simulator and computes the metrics.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from footfall._typing import FloatArray
from footfall.centroidal import ComState
from footfall.footsteps import (
    Footstep,
    Gait,
    Terrain,
)
from footfall.scenarios.common import (
    gait_from,
    open_scenario,
    perturbations_from,
    plan_from,
    recovery_steps,
    scenario_errors,
    terrain_from,
)
from footfall.scenarios.config import Table
from footfall.sim import FallCriteria, Perturbation
from footfall.sim.perturbations import last_perturbation_time
from footfall.sim.point_mass import simulate_point_mass
from footfall.walking import StepAdjustment, WalkingController, WalkingParameters


@dataclass(frozen=True)
class WalkingScenario:
    """A point-mass walking experiment, as read from a scenario file."""

    name: str
    description: str
    terrain: Terrain
    footsteps: tuple[Footstep, ...]
    gait: Gait
    parameters: WalkingParameters
    perturbations: tuple[Perturbation, ...]
    duration: float
    dt: float


@dataclass(frozen=True)
class WalkingResult:
    """Log (name → array) and metrics of one run."""

    scenario: WalkingScenario
    log: dict[str, FloatArray]
    metrics: dict[str, float | int | bool | None]


def _parameters(control: Table, model: Table) -> WalkingParameters:
    default = WalkingParameters(mass=1.0, dz_vrp=1.0)
    preview = control.get("preview", int, 4)
    poles = control.vector("dcm_poles", 2) if control.has("dcm_poles") else None
    parameters = WalkingParameters(
        mass=model.get("mass", float),
        dz_vrp=model.get("dz_vrp", float),
        dcm_gain=control.get("dcm_gain", float, default.dcm_gain),
        dcm_poles=poles,  # type: ignore[arg-type]
        preview=None if preview == 0 else preview,
        observer_gain=control.get("observer_gain", float, default.observer_gain),
        observer_force_limit=control.get("observer_force_limit", float, math.inf),
        leaning=control.get("leaning", bool, default.leaning),
        step_adjustment=StepAdjustment(
            control.choice("step_adjustment", tuple(s.value for s in StepAdjustment), "off")
        ),
        max_adjustment=control.get("max_adjustment", float, default.max_adjustment),
        prediction_step=control.get("prediction_step", float, default.prediction_step),
        adjustment_period=control.get("adjustment_period", float, default.adjustment_period),
    )
    model.finish()
    control.finish()
    return parameters


def load_walking_scenario(source: str | Path) -> WalkingScenario:
    """Read a walking scenario by built-in name or file path.

    Raises
    ------
    ScenarioError
        The file is missing or malformed; the message names the offending key.
    """
    root, folder = open_scenario(source, "walking")
    with scenario_errors(source):
        terrain = terrain_from(root.table("terrain"), folder)
        footsteps = plan_from(root.table("plan"), terrain)
        gait = gait_from(root.table("gait"))
        parameters = _parameters(root.table("control"), root.table("model"))
        perturbations = perturbations_from(root.get("perturbation", list, []))
        plan_end = gait.sequence(footsteps).end_time
        scenario = WalkingScenario(
            name=root.get("name", str, Path(str(source)).stem),
            description=root.get("description", str, ""),
            terrain=terrain,
            footsteps=footsteps,
            gait=gait,
            parameters=parameters,
            perturbations=perturbations,
            duration=root.get("duration", float, plan_end),
            dt=root.get("dt", float, 1e-3),
        )
        root.finish()
    return scenario


def run_walking_scenario(
    scenario: WalkingScenario, progress: Callable[[float], None] | None = None
) -> WalkingResult:
    """Simulate the scenario on the point-mass model and compute its metrics."""
    p = scenario.parameters
    controller = WalkingController(scenario.footsteps, scenario.gait, p, scenario.terrain)
    start = controller.planner.reference(controller.sequence(), 0.0)
    initial = ComState(start.dcm, np.zeros(3))  # at rest on the DCM: no initial error
    log = simulate_point_mass(
        controller.update,
        initial,
        p.mass,
        scenario.terrain,
        scenario.duration,
        scenario.perturbations,
        scenario.dt,
        falls=FallCriteria(min_height=0.35 * p.dz_vrp, max_leg_length=2.0 * p.dz_vrp),
        progress=progress,
    )
    series = log.arrays()
    b = controller.planner.b
    series["ecmp_realised"] = series["com"] - b**2 / p.mass * series["applied_force"]  # (5.27)
    # Against the reference the robot should track: shifted by (5.79) when leaning.
    error = np.linalg.norm(series["dcm"] - series["dcm_target"], axis=1)
    planned = np.array([f.position for f in scenario.footsteps])
    touchdowns = np.array([f.touchdown_time for f in scenario.footsteps])
    placed = series["footholds"].shape[0]
    foothold_error = np.linalg.norm(series["footholds"] - planned[:placed], axis=1)
    series["planned_footholds"] = planned
    series["touchdown_times"] = touchdowns
    metrics: dict[str, float | int | bool | None] = {
        "fell": log.fell,
        "duration_s": float(series["time"][-1]),
        "dcm_error_rms_m": float(np.sqrt(np.mean(error**2))),
        "dcm_error_max_m": float(error.max()),
        "foothold_error_max_m": float(foothold_error.max()),
        "foothold_error_rms_m": float(np.sqrt(np.mean(foothold_error**2))),
        "recovery_steps": recovery_steps(
            touchdowns[:placed], foothold_error, last_perturbation_time(scenario.perturbations)
        ),
        "steps_taken": placed - 1,
        "force_estimate_final_n": [float(v) for v in series["force_estimate"][-1]],  # type: ignore[dict-item]
    }
    return WalkingResult(scenario, series, metrics)
