"""Point-mass running scenarios (thesis Sec. 6.8.1): TOML files with ``kind = "running"``.

Tables: ``[model]``, ``[terrain]`` (as for walking, plus ``stones``), ``[reference]``
(``joystick``, ``footholds`` or ``stones``), ``[gait]`` (optionally ``[gait.design]`` for
(6.47)–(6.52)), ``[control]``, ``[initial]``, ``[[perturbation]]``, and ``[[variant]]``
entries that rerun the scenario with other perturbations or control settings (one run
each for x, y and z in ``run-perturbed``). :meth:`RunningScenario.run` returns one
:class:`~footfall.scenarios.experiment.Run` per variant.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.centroidal import ComState
from footfall.errors import ScenarioError
from footfall.footsteps import Footstep, Side, SteppingStonesTerrain, Terrain
from footfall.report import plot_running
from footfall.running import (
    FootholdList,
    FootholdReference,
    Joystick,
    RunningController,
    RunningParameters,
)
from footfall.scenarios.common import (
    perturbations_from,
    recovery_steps,
    running_parameters_from,
    terrain_from,
)
from footfall.scenarios.config import Table
from footfall.scenarios.experiment import (
    PLAIN,
    Experiment,
    ExperimentResult,
    Progress,
    Run,
    RunOptions,
    ScenarioFile,
)
from footfall.sim import FallCriteria, Perturbation
from footfall.sim.perturbations import last_perturbation_time
from footfall.sim.point_mass import simulate_point_mass


@dataclass(frozen=True)
class RunningVariant:
    """One run of a scenario: its name, perturbations and controller parameters."""

    name: str
    perturbations: tuple[Perturbation, ...]
    parameters: RunningParameters


def _reference(table: Table, terrain: Terrain) -> FootholdReference:
    kind = table.choice("type", ("joystick", "footholds", "stones"))
    reference: FootholdReference
    if kind == "joystick":
        times = table.numbers("times")
        yaw = table.numbers("yaw_rates_deg") if table.has("yaw_rates_deg") else (0.0,) * len(times)
        reference = Joystick(
            times,
            table.numbers("speeds"),
            [math.radians(w) for w in yaw],
            lateral_offset=table.get("lateral_offset", float, 0.1),
            start=table.vector("start", 3, (0.0, 0.0, 0.0)),  # type: ignore[arg-type]
            terrain=terrain,
        )
    else:
        if kind == "stones":
            if not isinstance(terrain, SteppingStonesTerrain):
                raise ScenarioError(
                    "'reference.type' = \"stones\" needs 'terrain.type' = \"stones\""
                )
            points = [tuple(stone[:3]) for stone in terrain.stones]
        else:
            points = [tuple(float(v) for v in p) for p in table.get("footholds", list)]
        side = Side(table.choice("first_side", ("left", "right"), "left"))
        footsteps = []
        for k, point in enumerate(points):
            footsteps.append(Footstep(np.array(point), side, float(k)))
            side = side.other
        reference = FootholdList(tuple(footsteps))
    table.finish()
    return reference


def _variants(
    root: Table, parameters: RunningParameters, base: tuple[Perturbation, ...]
) -> tuple[RunningVariant, ...]:
    """Return the ``[[variant]]`` runs, or the one nominal run if there are none."""
    variants = []
    for i, item in enumerate(root.get("variant", list, [])):
        table = Table(item, f"variant[{i}]")
        name = table.get("name", str)
        extra = table.get("perturbation", list, [])
        perturbations = base + perturbations_from(extra, f"variant[{i}].perturbation")
        variant_parameters = parameters
        if table.has("control"):
            overrides = table.table("control")
            margin = overrides.get("cross_over_margin", float, parameters.cross_over_margin or 0.0)
            variant_parameters = replace(
                parameters,
                cross_over_margin=None if margin <= 0.0 else margin,
                preview=overrides.get("preview", int, parameters.preview),
            )
            overrides.finish()
        table.finish()
        variants.append(RunningVariant(name, perturbations, variant_parameters))
    return tuple(variants) or (RunningVariant("nominal", base, parameters),)


def _step_table(log: Mapping[str, FloatArray], feet: FloatArray) -> dict[str, list[float]]:
    """Per stance: touch-down time, stance and flight time, apex, touch-down height, leg."""
    in_stance = log["in_stance"][:, 0] > 0.5
    t, com = log["time"], log["com"]
    starts = list(np.nonzero(in_stance[1:] & ~in_stance[:-1])[0] + 1)
    ends = list(np.nonzero(~in_stance[1:] & in_stance[:-1])[0] + 1)
    table: dict[str, list[float]] = {
        "touchdown_time_s": [],
        "stance_time_s": [],
        "flight_time_s": [],
        "apex_height_m": [],
        "touchdown_height_m": [],
        "touchdown_leg_m": [],
    }
    for k, start in enumerate(starts):
        end = next((e for e in ends if e > start), None)
        if end is None or k >= len(feet):
            break
        following = next((s for s in starts if s > end), len(t) - 1)
        table["touchdown_time_s"].append(float(t[start]))
        table["stance_time_s"].append(float(t[end] - t[start]))
        table["flight_time_s"].append(float(t[following] - t[end]))
        table["apex_height_m"].append(
            float(com[end : following + 1, 2].max() - feet[min(k + 1, len(feet) - 1), 2])
        )
        table["touchdown_height_m"].append(float(com[start, 2] - feet[k, 2]))
        table["touchdown_leg_m"].append(float(np.linalg.norm(com[start] - feet[k])))
    return table


def _intersection_spread(log: Mapping[str, FloatArray]) -> tuple[list[float], FloatArray]:
    """Return the range [m] of the force-ray floor intersection about its mean, per stance.

    Also returns the deviations χ_int − χ̄_int of every stance sample (Fig. 6.12), rows
    (t [s], Δx [m], Δy [m]).
    """
    in_stance = log["in_stance"][:, 0] > 0.5
    foot, com, force = log["stance_foot"], log["com"], log["applied_force"]
    spreads, deviations = [], []
    index = np.nonzero(in_stance)[0]
    for group in np.split(index, np.nonzero(np.diff(index) > 1)[0] + 1):
        if group.size < 5:
            continue
        inner = group[1:-1]  # the vertical force vanishes at the ends of stance
        f = force[inner]
        valid = f[:, 2] > 1e-6 * np.abs(f[:, 2]).max()
        points = com[inner][valid, :2] - f[valid, :2] / f[valid, 2:3] * (
            com[inner][valid, 2:3] - foot[inner][valid, 2:3]
        )
        deviation = points - points.mean(axis=0)
        spreads.append(float(np.linalg.norm(deviation, axis=1).max()))
        deviations.append(np.column_stack((log["time"][inner][valid], deviation)))
    return spreads, np.concatenate(deviations) if deviations else np.zeros((0, 3))


def _touchdown_times(log: Mapping[str, FloatArray]) -> FloatArray:
    """Return the time [s] of the first stance sample of each stance index."""
    in_stance = log["in_stance"][:, 0] > 0.5
    index = log["stance_index"][:, 0]
    first = in_stance & np.concatenate(([True], (index[1:] != index[:-1]) | ~in_stance[:-1]))
    return log["time"][first]


def _lateral_clearance(
    reference: FootholdReference, feet: FloatArray, touchdowns: FloatArray
) -> float | None:
    """Return the least distance [m] by which a foothold lies on its own side of the one before.

    Negative: the legs crossed. Measured across the heading of travel at the earlier one.
    """
    clearances = []
    for k in range(1, len(feet)):
        before = reference.foothold(k - 1, float(touchdowns[k - 1]))
        side = reference.foothold(k, float(touchdowns[k])).side
        left = np.array([-np.sin(before.heading), np.cos(before.heading)])
        clearances.append(float((feet[k, :2] - feet[k - 1, :2]) @ left) * side.lateral_sign)
    return min(clearances) if clearances else None


@dataclass(frozen=True)
class RunningScenario(Experiment):
    """A point-mass running experiment, as read from a scenario file."""

    kind = "running"

    terrain: Terrain
    reference: FootholdReference
    variants: tuple[RunningVariant, ...]
    project: bool
    initial: ComState
    dt: float

    @classmethod
    def load(cls, file: ScenarioFile, robot: str | None) -> RunningScenario:
        """Read the tables of a point-mass running scenario."""
        root = file.root
        terrain = terrain_from(root.table("terrain"), file.folder)
        reference = _reference(root.table("reference"), terrain)
        control, model = root.table("control"), root.table("model")
        project = control.get("project", bool, True)
        parameters = running_parameters_from(root.table("gait"), control, model.get("mass", float))
        model.finish()
        variants = _variants(
            root, parameters, perturbations_from(root.get("perturbation", list, []))
        )
        control.finish()
        initial = root.table("initial") if root.has("initial") else Table({}, "initial")
        start = initial.vector("position", 3, (0.0, 0.0, parameters.apex_height))
        velocity = initial.vector("velocity", 3, (0.0, 0.0, 0.0))
        initial.finish()
        return cls(
            *file.header(),
            terrain=terrain,
            reference=reference,
            variants=variants,
            project=project,
            initial=ComState(np.array(start), np.array(velocity)),
            duration=root.get("duration", float),
            dt=root.get("dt", float, 1e-3),
        )

    def summary(self) -> str:
        """Return the number of runs, their duration and rate."""
        return f"{len(self.variants)} run(s) of {self.duration:g} s at {1.0 / self.dt:g} Hz"

    def run(self, options: RunOptions = PLAIN) -> ExperimentResult:
        """Simulate every variant of the scenario on the point-mass runner."""
        runs = []
        progress = options.progress
        for i, variant in enumerate(self.variants):
            share = None
            if progress is not None:

                def share(f: float, i: int = i) -> None:
                    progress((i + f) / len(self.variants))

            runs.append(self._run_variant(variant, share))
        return ExperimentResult(self, tuple(runs))

    def figures(self, result: ExperimentResult, out_dir: Path) -> list[Path]:
        """Draw Fig. 6.10–6.12-like plots of every run."""
        return plot_running(result.runs, self.name, self.terrain, self.reference, self.dt, out_dir)

    def _run_variant(self, variant: RunningVariant, progress: Progress | None) -> Run:
        controller = RunningController(self.reference, variant.parameters)
        p = variant.parameters
        log = simulate_point_mass(
            lambda t, com, _: controller.update(t, com),
            self.initial,
            p.mass,
            self.terrain,
            self.duration,
            variant.perturbations,
            self.dt,
            self.project,
            # As in the thesis, a runner falls when its CoM hits the ground (here: comes within
            # 5 cm of it); a leg stretched beyond 1.6 Δz_TD or an infeasible plan also counts.
            FallCriteria(min_height=0.05, max_leg_length=1.6 * p.touchdown_height),
            progress,
        )
        series = log.arrays()
        feet = log.footholds
        steps = _step_table(series, feet)
        touchdowns = _touchdown_times(series)
        desired = np.array(
            [self.reference.foothold(k, float(touchdowns[k])).position for k in range(len(feet))]
        ).reshape(-1, 3)
        error = np.linalg.norm((feet - desired)[:, :2], axis=1)
        series["desired_footholds"] = desired
        metrics: dict[str, Any] = {
            "fell": log.fell,
            "fall_reason": log.fall_reason or None,
            "duration_s": float(series["time"][-1]),
            "dcm_error_rms_m": None,  # no DCM in running
            "dcm_error_max_m": None,
            "foothold_error_max_m": float(error[1:].max()) if error.size > 1 else None,
            "foothold_error_rms_m": float(np.sqrt(np.mean(error[1:] ** 2)))
            if error.size > 1
            else None,
            "recovery_steps": recovery_steps(
                touchdowns[1 : len(error)], error[1:], last_perturbation_time(variant.perturbations)
            ),
            "steps_taken": len(feet),
            "min_lateral_clearance_m": _lateral_clearance(self.reference, feet, touchdowns),
            "per_step": steps,  # stance and flight time, apex, touch-down height and leg
        }
        if not self.project:
            spreads, deviations = _intersection_spread(series)
            series["intersection_deviation"] = deviations
            if spreads:
                metrics["intersection_spread_m"] = {
                    "initial": max(spreads[:2]),
                    "steady_state": float(np.median(spreads[-5:])),
                }
        return Run(variant.name, series, metrics)
