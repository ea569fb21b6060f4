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
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.centroidal import ComState
from footfall.errors import ScenarioError
from footfall.footsteps import Footstep, Side, SteppingStonesTerrain, Terrain
from footfall.report import legend_beside, save_figure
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
    stance_edges,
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
    """Per stance: touch-down time, stance and flight time, apex, touch-down height, leg.

    Only stances whose flight ended in a touch-down within the run.
    """
    t, com = log["time"], log["com"]
    starts, ends = (list(edges) for edges in stance_edges(log["in_stance"][:, 0]))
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
        following = next((s for s in starts if s > end), None)
        if following is None:
            break  # the run ended in this flight: its time and apex are not known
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
    """Return the range [m] of the force-ray floor intersection per stance (Fig. 6.12).

    The leg force of a stance meets the floor at χ_int(t_s) = χ − F_χ/F_z (z − z_floor)
    (6.21); the range is the larger, over χ ∈ {x, y}, of max χ_int − min χ_int over the
    stance (its deviation from the mean χ̄_int, peak to peak, as Fig. 6.12 plots it). Also
    returns the deviations χ_int − χ̄_int of every stance sample, rows (t [s], Δx [m],
    Δy [m]), the mean taken over the stance's samples.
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
        spreads.append(float(np.ptp(points, axis=0).max()))
        deviations.append(
            np.column_stack((log["time"][inner][valid], points - points.mean(axis=0)))
        )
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


def _stones_missed(
    terrain: Terrain, reference: FootholdReference, desired: FloatArray, feet: FloatArray
) -> int | None:
    """Return how many footholds landed off the stone they aimed at (None: no stones).

    A foothold aims at the stone whose centre is its desired foothold; it is on it when it
    lies inside the stone's square.
    """
    if not isinstance(terrain, SteppingStonesTerrain) or not isinstance(reference, FootholdList):
        return None
    stones = terrain.stones
    missed = 0
    for aim, foot in zip(desired, feet, strict=True):
        stone = stones[np.argmin(np.linalg.norm(stones[:, :2] - aim[:2], axis=1))]
        missed += bool(np.abs(foot[:2] - stone[:2]).max() > stone[3])
    return missed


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
        # The point mass's feet exist only at touch-down: the preview is solved where the
        # motion uses it, not at every tick (the same motion, see RunningController).
        controller = RunningController(self.reference, variant.parameters, preview_every_tick=False)
        p = variant.parameters
        log = simulate_point_mass(
            controller,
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
        recovery = recovery_steps(
            touchdowns[: len(error)], error, last_perturbation_time(variant.perturbations)
        )
        metrics: dict[str, Any] = {
            "fell": log.fell,
            "fall_reason": log.fall_reason or None,
            "duration_s": float(series["time"][-1]),
            "dcm_error_rms_m": None,  # no DCM in running
            "dcm_error_max_m": None,
            "foothold_error_max_m": float(error.max()) if error.size else None,
            "foothold_error_rms_m": float(np.sqrt(np.mean(error**2))) if error.size else None,
            "recovery_steps": None if log.fell else recovery,
            "stones_missed": _stones_missed(self.terrain, self.reference, desired, feet),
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


def plot_running(
    runs: Sequence[Run],
    name: str,
    terrain: Terrain,
    reference: FootholdReference,
    dt: float,
    out_dir: Path,
) -> list[Path]:
    """Plot point-mass running runs like Fig. 6.10–6.12; return the PNG paths.

    ``reference`` is the runs' footstep reference (a joystick's path is drawn against the
    CoM), ``dt`` [s] their tick.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    out_dir.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    joystick = reference if isinstance(reference, Joystick) else None

    fig, axes = plt.subplots(len(runs), 3, figsize=(12.0, 3.2 * len(runs)), squeeze=False)
    for row, run in zip(axes, runs, strict=True):
        log = run.log
        t, com, vel = log["time"], log["com"], log["com_velocity"]
        path = np.zeros((len(t), 2))  # the joystick's nominal CoM path, if any
        if joystick is not None:
            path = np.array([joystick.pose(float(ti))[:2] for ti in t])
        stance = log["in_stance"][:, 0] > 0.5
        perturbed = np.linalg.norm(log["perturbation"], axis=1) > 0.0
        coords = [
            (com[:, 0] - path[:, 0], vel[:, 0], "Δx [m]", "ẋ [m/s]"),
            (com[:, 1] - path[:, 1], vel[:, 1], "Δy [m]", "ẏ [m/s]"),
            (com[:, 2], vel[:, 2], "z [m]", "ż [m/s]"),
        ]
        for ax, (a, b, xl, yl) in zip(row, coords, strict=True):
            for mask, colour, label in (
                (~stance, "tab:blue", "flight"),
                (stance & ~perturbed, "tab:green", "stance"),
                (stance & perturbed, "tab:red", "stance, force on"),
            ):
                ax.plot(a[mask], b[mask], ".", markersize=1.0, color=colour, label=label)
            ax.plot(a[0], b[0], "k*", markersize=9)
            ax.set_xlabel(xl)
            ax.set_ylabel(yl)
            ax.grid(True, alpha=0.3)
        row[0].set_title(run.name, loc="left")
    legend_beside(axes[0, 2], markerscale=8)
    fig.suptitle(f"{name}: phase plots (cf. Fig. 6.10; star: start)")
    paths.append(save_figure(fig, out_dir / "running_phase.png", 110))

    points = np.concatenate(
        [np.vstack((run.log["com"][:, :2], run.log["desired_footholds"][:, :2])) for run in runs]
    )
    low, high = points.min(axis=0) - 0.15, points.max(axis=0) + 0.15
    top_height = float(np.clip(9.0 * (high[1] - low[1]) / (high[0] - low[0]), 1.5, 6.0))
    fig, (top, errors) = plt.subplots(
        2, 1, figsize=(12.0, top_height + 4.0), gridspec_kw={"height_ratios": (top_height, 3.0)}
    )
    if isinstance(terrain, SteppingStonesTerrain):
        for cx, cy, _, half in terrain.stones:
            top.add_patch(Rectangle((cx - half, cy - half), 2 * half, 2 * half, color="0.85"))
    for run in runs:
        log = run.log
        (line,) = top.plot(
            log["com"][:, 0], log["com"][:, 1], linewidth=0.8, label=f"CoM ({run.name})"
        )
        colour = line.get_color()
        desired = log["desired_footholds"]
        top.plot(desired[:, 0], desired[:, 1], "o", color=colour, mfc="none", markersize=5)
        top.plot(log["footholds"][:, 0], log["footholds"][:, 1], "x", color=colour)
        error = np.linalg.norm((log["footholds"] - desired)[:, :2], axis=1)
        errors.plot(np.arange(error.size), 100 * error, "o-", color=colour, label=run.name)
    top.plot([], [], "ko", mfc="none", markersize=5, label="desired footholds")
    top.plot([], [], "kx", label="placed footholds")
    top.set_xlim(low[0], high[0])
    top.set_ylim(low[1], high[1])
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    legend_beside(top, fontsize=8)
    top.set_title(f"{name}: CoM and footholds (o: desired, x: placed)")
    errors.set_xlabel("step")
    errors.set_ylabel("foothold error [cm]")
    errors.grid(True, alpha=0.3)
    legend_beside(errors)
    paths.append(save_figure(fig, out_dir / "running_footholds.png", 110))

    steps = runs[0].metrics["per_step"]
    fig, axes = plt.subplots(5, 1, figsize=(9.0, 9.0), sharex=True)
    rows = [
        ("stance_time_s", "T_s [s]"),
        ("flight_time_s", "T_f [s]"),
        ("apex_height_m", "apex [m]"),
        ("touchdown_height_m", "Δz_TD [m]"),
        ("touchdown_leg_m", "leg at TD [m]"),
    ]
    for ax, (key, label) in zip(axes, rows, strict=True):
        ax.plot(steps["touchdown_time_s"], steps[key], "o-", markersize=3)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("touch-down time [s]")
    axes[0].set_title(f"{name} ({runs[0].name}): gait per step")
    paths.append(save_figure(fig, out_dir / "running_steps.png", 110))

    deviation = runs[0].log.get("intersection_deviation")
    if deviation is not None and len(deviation):
        fig, ax = plt.subplots(figsize=(10.0, 3.5))
        pieced = np.arange(len(deviation)) * dt  # stance phases pieced together
        ax.plot(pieced, 1000 * deviation[:, 1], label="x_int − mean")
        ax.plot(pieced, 1000 * deviation[:, 2], label="y_int − mean")
        ax.set_xlabel("time in stance, stances pieced together [s]")
        ax.set_ylabel("deviation [mm]")
        ax.set_title(f"{name}: force-ray intersection about its mean (cf. Fig. 6.12)")
        ax.grid(True, alpha=0.3)
        legend_beside(ax)
        paths.append(save_figure(fig, out_dir / "force_focus.png", 110))
    return paths
