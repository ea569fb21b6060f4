"""Whole-body running scenarios: BID running in MuJoCo (``kind = "whole-body-run"``).

Beside the tables every whole-body scenario has (:mod:`footfall.scenarios.robot_experiment`),
a file may give a walk to start with (``[walk]``: ``steps`` straight ahead of
``step_length`` [m] and ``step_duration`` [s], ``double_support_duration`` [s],
``narrowing_steps`` (:meth:`Walk.footsteps`: over how many steps the feet close in to the
run's lateral offset) and the DCM keys of
:func:`~footfall.scenarios.common.walking_parameters_from`; the run begins at the
touch-down of the last of them, :class:`~footfall.whole_body.WalkToRunAdapter`; without a
walk it begins at once from standing), the virtual joystick (``[run]``: knot ``times`` [s]
after the run begins, ``speeds`` [m/s] there, ramped from the CoM's speed when it begins,
optional ``yaw_rates`` [rad/s], the footholds' ``lateral_offset`` from the path [m]
(default: half the cross-over margin, which is a sole's width and :data:`FOOT_GAP`) and
the swings' ``clearance`` [m]) and the gait design of Sec. 6.7.1 (``[gait]``), scaled to the
robot: ``flight_fraction`` f_flight, and as shares of the robot's straight-leg CoM height h
(:func:`~footfall.whole_body.straight_leg_com_height`) the largest stride
(``stride``, Δx_stride,max / h), the touch-down leg (``touchdown_leg``, l_leg,TD,max / h) and
the nominal touch-down height (``touchdown_height``, Δz_TD,nominal / h), and the nominal
apex rise ``apex_rise`` [m], ``impact_replan`` [s] (the runner's
:class:`~footfall.running.RunningParameters`; 0, the default: none) and
``preview_period`` [s] (0, the default: a preview every tick). The defaults are the
thesis's Toro values (f_flight 0.7, 1.4 m, 0.86 m, 0.86 m, 0.06 m) over Talos's
h = 0.928 m, standing in for Toro's, which the text does not give. ``preview`` is the
BID preview's N. ``[robots.NAME]`` may replace the keys of both tables.

The metrics compare the CoM with the joystick's path, where the soles landed with the BID
targets, and list the phases' durations, the ground reaction forces and the joints'
torques and speeds against their limits.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import numpy.typing as npt

from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY, ComState
from footfall.errors import ScenarioError
from footfall.footsteps import FiniteFootGait, Footstep, Side, straight_walk
from footfall.robot import RobotModel
from footfall.running import GaitDesign, Joystick, RunningController, RunningParameters
from footfall.scenarios.common import stance_edges
from footfall.scenarios.experiment import PLAIN, ExperimentResult, Run, RunOptions, ScenarioFile
from footfall.scenarios.robot_experiment import RobotTables, WholeBodyExperiment, WholeBodySettings
from footfall.scenarios.whole_body_walk import robot_walking_parameters, standing_feet
from footfall.sim import Perturbation
from footfall.sim.loop import run_whole_body
from footfall.walking import WalkingController, WalkingParameters
from footfall.whole_body import (
    FootMeasurement,
    RunningAdapter,
    WalkingAdapter,
    WalkToRunAdapter,
    WholeBodyEmbedding,
    start_running,
    straight_leg_com_height,
)

FOOT_GAP = 0.02
"""Least gap [m] between the soles of feet placed side by side (cross-over avoidance)."""

TILTED_SOLE = float(np.radians(3.0))
"""A stance sole tilted more than this [rad] from level stands on an edge, not flat."""

TORO_HEIGHT = 0.928
"""The straight-leg CoM height [m] the thesis's Toro values are scaled by (Talos's)."""


@dataclass(frozen=True)
class Walk:
    """The straight DCM walk a run starts with (``[walk]``).

    Attributes
    ----------
    steps
        Steps before the run begins, at the touch-down of the last.
    step_length, step_duration
        [m], [s].
    narrowing_steps
        Steps over which the feet close in from where they stand to the run's lateral
        offset (0: the walk keeps its width); see :meth:`footsteps`.
    gait
        Finite-foot transition phases.
    parameters
        The DCM walker's model and gains (mass and Δz_vrp the robot's).
    """

    steps: int
    step_length: float
    step_duration: float
    narrowing_steps: int
    gait: FiniteFootGait
    parameters: WalkingParameters

    @classmethod
    def read(cls, tables: RobotTables, model: RobotModel) -> Walk:
        """Read ``[walk]`` for the robot of ``model`` (standing in its reference posture).

        Raises
        ------
        ScenarioError
            Fewer than one step.
        """
        table = tables.table("walk")
        steps = table.get("steps", int)
        if steps < 1:
            raise ScenarioError(f"'walk.steps' must be at least 1, got {steps}")
        step_length = table.get("step_length", float)
        step_duration = table.get("step_duration", float)
        narrowing_steps = table.get("narrowing_steps", int, 0)
        if narrowing_steps < 0:
            raise ScenarioError(f"'walk.narrowing_steps' must be at least 0, got {narrowing_steps}")
        gait = FiniteFootGait(
            double_support_duration=table.get("double_support_duration", float, 0.2)
        )
        parameters = robot_walking_parameters(table, model)
        table.finish()
        return cls(steps, step_length, step_duration, narrowing_steps, gait, parameters)

    def footsteps(
        self, left: FloatArray, right: FloatArray, lateral_offset: float
    ) -> tuple[Footstep, ...]:
        """Return the walk's footsteps from the soles standing at ``left``, ``right`` [m].

        Straight ahead, on past the hand-over. Footstep k of the walk (k ≥ 1) stands
        ``lateral_offset`` [m] beside the path, as the run's will, from k =
        ``narrowing_steps`` on, and closer to the standing width before, linearly: along
        the leg (6.46), a foothold as wide as the standing feet pushes the first running
        stance's CoM sideways, where the run's feet, nearly under the CoM, push it little
        (README: running).
        """
        middle = 0.5 * (left + right)
        width = float(left[1] - right[1])
        footsteps = straight_walk(
            self.steps + 2,  # the plan goes on past the hand-over
            self.step_length,
            width,
            self.step_duration,
            start=(float(middle[0]), float(middle[1]), 0.0),
        )
        if not self.narrowing_steps:
            return footsteps
        narrowed = list(footsteps[:2])  # the standing feet
        for k, footstep in enumerate(footsteps[2:], start=1):
            share = min(1.0, k / self.narrowing_steps)
            half = 0.5 * width + share * (lateral_offset - 0.5 * width)
            x, _, z = footstep.position
            narrowed.append(
                footstep.moved_to([x, middle[1] + half * footstep.side.lateral_sign, z])
            )
        return tuple(narrowed)


@dataclass(frozen=True)
class WholeBodyRunScenario(WholeBodyExperiment):
    """A whole-body running experiment, as read from a scenario file for one robot."""

    kind = "whole-body-run"
    robot_tables = frozenset({"walk", "run", "gait"})

    settings: WholeBodySettings
    walk: Walk | None
    times: tuple[float, ...]
    speeds: tuple[float, ...]
    yaw_rates: tuple[float, ...]
    lateral_offset: float
    clearance: float
    parameters: RunningParameters
    perturbations: tuple[Perturbation, ...]

    @classmethod
    def load(cls, file: ScenarioFile, robot: str | None) -> WholeBodyRunScenario:
        """Read the robot's tables of a whole-body running scenario."""
        tables = RobotTables.read(file.root, robot, cls.robot_tables)
        model = RobotModel(tables.description)
        walk = Walk.read(tables, model) if file.root.has("walk") else None
        run = tables.table("run")
        times = tuple(float(t) for t in run.get("times", list))
        speeds = tuple(float(v) for v in run.get("speeds", list))
        yaw_rates = tuple(float(w) for w in run.get("yaw_rates", list, [0.0] * len(times)))
        # Feet side by side must not touch: the legs keep a sole's width and a gap apart.
        margin = 2.0 * tables.description.sole.half_width + FOOT_GAP
        lateral_offset = run.get("lateral_offset", float, 0.5 * margin)
        clearance = run.get("clearance", float, 0.08)
        run.finish()
        gait = tables.table("gait")
        h = straight_leg_com_height(tables.description)
        scale = h / TORO_HEIGHT
        design = GaitDesign(
            flight_fraction=gait.get("flight_fraction", float, 0.7),
            max_stride=h * gait.get("stride", float, 1.4 / TORO_HEIGHT),
            max_touchdown_leg=h * gait.get("touchdown_leg", float, 0.86 / TORO_HEIGHT),
            nominal_touchdown_height=h * gait.get("touchdown_height", float, 0.86 / TORO_HEIGHT),
            nominal_apex_rise=gait.get("apex_rise", float, 0.06 * scale),
        )
        preview = gait.get("preview", int, 3)
        impact_replan = gait.get("impact_replan", float, 0.0)
        preview_period = gait.get("preview_period", float, 0.0)
        gait.finish()
        parameters = RunningParameters(
            model.total_mass,
            touchdown_height=design.nominal_touchdown_height,
            apex_height=design.nominal_touchdown_height + design.nominal_apex_rise,
            preview=preview,
            cross_over_margin=margin,
            max_touchdown_leg=design.max_touchdown_leg,
            gait_design=design,
            impact_replan=impact_replan or None,
            preview_period=preview_period,
        )
        return cls(
            *file.header(),
            settings=WholeBodySettings.read(tables, model),
            walk=walk,
            times=times,
            speeds=speeds,
            yaw_rates=yaw_rates,
            lateral_offset=lateral_offset,
            clearance=clearance,
            parameters=parameters,
            perturbations=tables.perturbations(),
            duration=file.root.get("duration", float),
        )

    def summary(self) -> str:
        """Return the robot, walk, top speed, duration and perturbations of the run."""
        walk = "" if self.walk is None else f"{self.walk.steps} walking steps, then "
        return (
            f"{self.robot} in MuJoCo: {walk}BID running up to {max(self.speeds):g} m/s, "
            f"{self.duration:g} s at 1000 Hz, {len(self.perturbations)} perturbation(s)"
        )

    def push_moments(self, step: int | None, phases: Sequence[str] | None) -> dict[str, float]:
        """Return a push time in the middle of the run (the phase is where it falls)."""
        return {"mid-run": 0.5 * self.duration}

    def joystick(self, t: float, com: ComState, yaw: float, side: Side) -> Joystick:
        """Return the virtual joystick of a run that begins at ``t`` [s] on foot ``side``.

        Its path starts at the CoM, along ``yaw`` [rad], at the CoM's speed along it.
        """
        speed = float(np.cos(yaw) * com.velocity[0] + np.sin(yaw) * com.velocity[1])
        return Joystick(
            [t, *(t + k for k in self.times)],
            [speed, *self.speeds],
            [0.0, *self.yaw_rates],
            lateral_offset=self.lateral_offset,
            start=(float(com.position[0]), float(com.position[1]), yaw),
            first_side=side,
        )

    def embedding(self, robot: RobotModel, solver: str) -> WholeBodyEmbedding[Any]:
        """Return the scenario's runner (walker first, with a walk) on ``robot`` standing."""
        gains, description = self.settings.wbc_gains, robot.description
        offset = description.left_foot.sole_offset[:2]

        def runner(
            t: float, com: ComState, side: Side, foot: FootMeasurement, first_step: int
        ) -> RunningAdapter:
            joystick = self.joystick(t, com, foot.yaw, side)
            running = RunningController(joystick, self.parameters, touchdown_from_height=False)
            return start_running(running, offset, t, com, foot, first_step)

        left, right = standing_feet(robot)
        com = ComState(robot.com.copy(), robot.com_velocity.copy())
        if self.walk is None:
            sole = FootMeasurement(left, 0.0, np.zeros(3))
            return WholeBodyEmbedding(
                robot, runner(0.0, com, Side.LEFT, sole, 0), gains, solver, clearance=self.clearance
            )
        walk = self.walk
        footsteps = walk.footsteps(left, right, self.lateral_offset)
        walking = WalkingController(
            footsteps, walk.gait, walk.parameters, initial_velocity=robot.com_velocity
        )
        adapter = WalkToRunAdapter(WalkingAdapter(walking), walk.steps + 1, runner)
        return WholeBodyEmbedding(robot, adapter, gains, solver, clearance=self.clearance)

    def run(self, options: RunOptions = PLAIN) -> ExperimentResult:
        """Simulate the scenario in MuJoCo and compute its metrics."""
        solver = self.solver(options)
        run = run_whole_body(
            self.settings.robot,
            lambda robot: self.embedding(robot, solver),
            self.duration,
            perturbations=self.perturbations,
            sensing=self.settings.sensing,
            progress=options.progress,
            viewer=options.viewer,
            video=options.video,
            world=self.settings.world,
        )
        adapter = run.controller.reduced
        start: float | None = 0.0
        if isinstance(adapter, WalkToRunAdapter):
            start = adapter.handover_time  # None: the walk did not get there
            adapter = adapter.running
        log = dict(run.log)
        metrics: dict[str, Any] = {"robot": self.robot, "fell": run.fell}
        metrics["run_start_s"] = start
        if log and adapter is not None and start is not None:
            log["touchdown_times"] = np.array(adapter.touchdown_times)
            log["footholds"] = np.array(adapter.running.placed).reshape(-1, 3)
            log["foothold_targets"] = np.array(adapter.targets).reshape(-1, 3)
            metrics.update(self._metrics(log, run.controller.robot, start))
        if run.video is not None:
            metrics["video"] = str(run.video)
        return ExperimentResult(self, (Run(self.name, log, metrics),))

    def figures(self, result: ExperimentResult, out_dir: Path) -> list[Path]:
        """Draw a Fig. 6.14-like plot: CoM against the joystick, footholds, GRF vs plan.

        Nothing when the run never began (the walk fell, or the scenario ended, before the
        hand-over): there is no joystick path or foothold to draw.
        """
        if not result.log or result.runs[0].metrics["run_start_s"] is None:
            return []
        return [plot_whole_body_run(result.log, self.label, out_dir)]

    def _metrics(
        self, log: Mapping[str, FloatArray], robot: RobotModel, start: float
    ) -> dict[str, Any]:
        """Return the running metrics, over the ticks from the run's ``start`` [s] on."""
        ticks = log["time"] >= start
        t = log["time"][ticks]
        if not t.size:
            return {"duration_s": float(log["time"][-1]), "touchdowns": 0}
        starts, ends = stance_edges(log["in_stance"][ticks, 0])
        flights = [
            float(t[s] - t[e]) for e in ends for s in starts[starts > e][:1]
        ]  # take-off to the next touch-down
        stances = [float(t[e] - t[s]) for s in starts for e in ends[ends > s][:1]]
        weight = self.settings.mass * GRAVITY
        error = log["com"][ticks, :2] - log["joystick"][ticks, :2]
        # Where each foot landed against its BID target at the touch-down (stance 0's foot
        # stood there from the start).
        targets = log["foothold_targets"]
        landed = log["footholds"][1 : 1 + len(targets)]
        foothold_error = np.linalg.norm(landed[:, :2] - targets[: len(landed), :2], axis=1)
        # The steady window: from the first knot at the top speed to the last.
        top = [k for k, v in zip(self.times, self.speeds, strict=True) if v == max(self.speeds)]
        steady = (t >= start + top[0]) & (t <= start + top[-1])
        speed = 0.0
        if np.count_nonzero(steady) > 1:
            com = log["com"][ticks][steady]
            span = t[steady][-1] - t[steady][0]
            speed = float(np.linalg.norm(com[-1, :2] - com[0, :2]) / span)
        limits = robot.model.velocityLimit[6:]
        return {
            "duration_s": float(t[-1]),
            "touchdowns": len(log["touchdown_times"]),
            "speed_mps": speed,
            "flight_time_min_s": min(flights) if flights else 0.0,
            "flight_fraction": (
                float(np.sum(flights) / (np.sum(flights) + np.sum(stances))) if flights else 0.0
            ),
            "stance_time_s": float(np.mean(stances)) if stances else 0.0,
            "peak_grf_body_weights": float(log["applied_force"][ticks, 2].max() / weight),
            "com_error_rms_m": float(np.sqrt(np.mean(np.sum(error**2, axis=1)))),
            "foothold_error_rms_m": (
                float(np.sqrt(np.mean(foothold_error**2))) if foothold_error.size else 0.0
            ),
            "max_torque_ratio": float(log["torque_ratio"].max()),
            "max_joint_speed_ratio": float(np.max(np.abs(log["joint_velocities"]) / limits)),
            "qp_failures": int(np.sum(log["qp_ok"] == 0.0)),
            "tick_ms_median": 1e3 * float(np.median(log["tick_s"])),
            "tick_ms_p99": 1e3 * float(np.percentile(log["tick_s"], 99)),
            **contact_metrics(log, ticks),
        }


def contact_metrics(
    log: Mapping[str, FloatArray], ticks: npt.NDArray[np.bool_]
) -> dict[str, float]:
    """Return how the running stances met the QP's flat-contact model, over ``ticks``.

    The QP holds a stance sole as a flat contact (4.1)–(4.4), (4.21): forces at its four
    corners, the sole at rest. A sole that touches down tilted stands on an edge until it
    has rolled flat, and the ground's force departs from the QP's. The metrics:

    - ``landing_tilt_deg_median``, ``landing_tilt_deg_max``: the landing sole's tilt from
      level (``{side}_sole_tilt``) at each sensed touch-down [deg];
    - ``stance_tilted_share``: the share of stance ticks whose stance sole is tilted more
      than :data:`TILTED_SOLE`;
    - ``qp_impulse_gap_median_ns``: per stance, the horizontal impulse of the QP's contact
      forces (``qp_contact_force``) against that of F_ext,des (``force_command``), the
      median over the stances [N s] (the median: the stance of a fall asks for anything);
    - ``ground_impulse_gap_median_ns``: the same for the measured ground reaction force
      (``applied_force``) against the QP's [N s];
    - ``base_angular_speed_rms_radps``: the RMS of the base's angular speed [rad/s].
    """
    time = log["time"][ticks]
    side = log["stance_side"][ticks, 0]
    tilt = np.where(side > 0, log["left_sole_tilt"][ticks], log["right_sole_tilt"][ticks])
    stance = side != 0.0
    landing = np.searchsorted(time, log["touchdown_times"])
    landing = landing[landing < time.size]
    starts, ends = stance_edges(log["in_stance"][ticks, 0])
    dt = float(np.median(np.diff(time))) if time.size > 1 else 0.0
    horizontal = {
        key: log[key][ticks, :2] for key in ("force_command", "qp_contact_force", "applied_force")
    }
    # Per tick, horizontal [N]: the QP's force against F_ext,des, the ground's against the QP's.
    differences = {
        "qp": horizontal["qp_contact_force"] - horizontal["force_command"],
        "ground": horizontal["applied_force"] - horizontal["qp_contact_force"],
    }
    gaps: dict[str, list[float]] = {"qp": [], "ground": []}
    for begin in starts:
        end = ends[ends > begin][:1]
        if not end.size:
            continue
        window = slice(int(begin), int(end[0]))
        for name, difference in differences.items():
            gaps[name].append(float(np.linalg.norm(difference[window].sum(axis=0) * dt)))
    angular = log["base_velocity"][ticks, 3:]

    def median(values: list[float]) -> float:
        return float(np.median(values)) if values else 0.0

    landed = np.degrees(tilt[landing]) if landing.size else np.zeros(1)
    return {
        "landing_tilt_deg_median": float(np.median(landed)),
        "landing_tilt_deg_max": float(np.max(landed)),
        "stance_tilted_share": float(np.mean(tilt[stance] > TILTED_SOLE)) if stance.any() else 0.0,
        "qp_impulse_gap_median_ns": median(gaps["qp"]),
        "ground_impulse_gap_median_ns": median(gaps["ground"]),
        "base_angular_speed_rms_radps": float(np.sqrt(np.mean(np.sum(angular**2, axis=1)))),
    }


def plot_whole_body_run(log: Mapping[str, FloatArray], name: str, out_dir: Path) -> Path:
    """Draw a Fig. 6.14-like plot of a whole-body run; return the PNG's path.

    The CoM against the joystick path (x, y over time; top view with the footholds) and
    the vertical ground reaction force against the BID plan's (6.45).
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    t = log["time"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 10), constrained_layout=True)
    for axis, label in enumerate("xy"):
        axes[0].plot(t, log["com"][:, axis], label=f"CoM {label}")
        axes[0].plot(t, log["joystick"][:, axis], "k--", lw=0.8, label=f"joystick {label}")
    axes[0].set(xlabel="t [s]", ylabel="[m]", title=f"{name}: CoM and joystick path")
    axes[0].legend(loc="upper left", fontsize=8)
    axes[1].plot(log["com"][:, 0], log["com"][:, 1], label="CoM")
    axes[1].plot(log["joystick"][:, 0], log["joystick"][:, 1], "k--", lw=0.8, label="joystick")
    feet = log["footholds"]
    axes[1].plot(feet[:, 0], feet[:, 1], "o", mfc="none", label="BID footholds")
    axes[1].set(xlabel="x [m]", ylabel="y [m]", title="top view")
    axes[1].set_aspect("equal", adjustable="datalim")
    axes[1].legend(loc="upper left", fontsize=8)
    axes[2].plot(t, log["applied_force"][:, 2], label="measured")
    axes[2].plot(t, log["force_command"][:, 2], "--", label="BID plan (6.45)")
    axes[2].set(xlabel="t [s]", ylabel="F_z [N]", title="vertical ground reaction force")
    axes[2].legend(loc="upper right", fontsize=8)
    path = out_dir / f"{name}_running.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
