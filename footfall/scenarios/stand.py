"""Standing balance in MuJoCo (``kind = "balance"``): a robot standing, perturbed.

The reduced controller is :class:`~footfall.whole_body.BalanceController`: the CoM follows
a script by a PD force law (by default it holds its start), the torso keeps its initial
orientation. :func:`simulate_standing` runs any script, with extra whole-body tasks (a
hand reaching, see :mod:`footfall.scenarios.stand_reach`) and posture targets; a balance
scenario file gives the robot, ``duration`` [s] and the perturbations beside the common
whole-body tables (:mod:`footfall.scenarios.robot_experiment`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from footfall.errors import ScenarioError
from footfall.report import save_figure
from footfall.robot import RobotDescription, RobotModel
from footfall.scenarios.experiment import PLAIN, ExperimentResult, Run, RunOptions, ScenarioFile
from footfall.scenarios.robot_experiment import RobotTables, WholeBodyExperiment, WholeBodySettings
from footfall.sim import Perturbation
from footfall.sim.loop import ClosedLoopRun, run_whole_body
from footfall.sim.sensing import EXACT, Sensing
from footfall.sim.world import NOMINAL, WorldDifference
from footfall.wbc import Task, WbcGains
from footfall.whole_body import BalanceController, BalanceScript, WholeBodyEmbedding, com_sine

PUSH_TIME = 0.5
"""When a standing push envelope pushes [s]: after the robot has settled on its feet."""


def simulate_standing(
    description: RobotDescription,
    duration: float,
    script: Callable[[RobotModel], BalanceScript] | None = None,
    perturbations: Sequence[Perturbation] = (),
    posture: Mapping[str, float] | None = None,
    gains: WbcGains | None = None,
    solver: str = "daqp",
    extra_tasks: Callable[[RobotModel], Sequence[Task]] | None = None,
    sensing: Sensing = EXACT,
    options: RunOptions = PLAIN,
    log_frames: Sequence[str] = (),
    world: WorldDifference = NOMINAL,
) -> ClosedLoopRun:
    """Simulate the robot standing under a balance script for ``duration`` [s].

    Parameters
    ----------
    script
        Builds the script from the robot at its start (default: hold the start CoM).
    perturbations
        On the root body, unknown to the controller.
    posture
        Replaces joint angles [rad] of the posture task's reference (say, beyond a limit,
        which the QP's joint limit bounds must then hold).
    gains, solver
        Whole-body weights and gains, and the QP backend's name.
    extra_tasks
        Builds further tasks (a hand's frame task) for the robot.
    log_frames
        Frames whose positions and references to log (see
        :func:`~footfall.sim.loop.run_whole_body`).
    world
        How the simulated robot differs from the controller's model.

    Raises
    ------
    RobotModelError
        ``posture`` names a joint the robot lacks.
    """

    def controller(robot: RobotModel) -> WholeBodyEmbedding[BalanceController]:
        plan = script(robot) if script is not None else com_sine(0.0, 1.0, robot.com.copy())
        tasks = extra_tasks(robot) if extra_tasks is not None else ()
        embedding = WholeBodyEmbedding(
            robot, BalanceController(robot.total_mass, plan), gains, solver, extra_tasks=tasks
        )
        for joint, angle in (posture or {}).items():
            embedding.wbc.posture.reference[robot.joint_index(joint)] = angle
        return embedding

    return run_whole_body(
        description,
        controller,
        duration,
        perturbations=perturbations,
        sensing=sensing,
        progress=options.progress,
        viewer=options.viewer,
        video=options.video,
        frames=log_frames,
        world=world,
    )


def balance_metrics(run: ClosedLoopRun) -> dict[str, Any]:
    """Return the fall, CoM tracking (horizontal), torque, QP and tick metrics of a run.

    The video's path is added if one was recorded.
    """
    log = run.log
    video = {} if run.video is None else {"video": str(run.video)}
    if not log:
        return {"fell": True, "duration_s": 0.0, **video}
    error = np.linalg.norm((log["com"] - log["com_ref"])[:, :2], axis=1)
    return {
        "fell": run.fell,
        "duration_s": float(log["time"][-1]),
        "com_error_rms_m": float(np.sqrt(np.mean(error**2))),
        "com_error_max_m": float(error.max()),
        "max_torque_ratio": float(log["torque_ratio"].max()),
        "qp_failures": int(np.sum(log["qp_ok"] == 0.0)),
        "tick_ms_median": 1e3 * float(np.median(log["tick_s"])),
        "tick_ms_p99": 1e3 * float(np.percentile(log["tick_s"], 99)),
        **video,
    }


class StandingExperiment(WholeBodyExperiment):
    """A whole-body experiment in which the robot stands: pushed at ``PUSH_TIME``."""

    def push_moments(self, step: int | None, phases: Sequence[str] | None) -> dict[str, float]:
        """Return one moment, standing, at ``PUSH_TIME``.

        Raises
        ------
        ScenarioError
            A step or phases are asked for: a standing robot takes no steps.
        """
        if step is not None or phases:
            raise ScenarioError(f"{self.name}: a standing robot has no steps or step phases")
        return {"standing": PUSH_TIME}


@dataclass(frozen=True)
class BalanceScenario(StandingExperiment):
    """A robot standing in MuJoCo, perturbed."""

    kind = "balance"

    settings: WholeBodySettings
    perturbations: tuple[Perturbation, ...]

    @classmethod
    def load(cls, file: ScenarioFile, robot: str | None) -> BalanceScenario:
        """Read the robot, duration and perturbations."""
        tables = RobotTables.read(file.root, robot, cls.robot_tables)
        return cls(
            *file.header(),
            settings=WholeBodySettings.read(tables),
            perturbations=tables.perturbations(),
            duration=file.root.get("duration", float),
        )

    def summary(self) -> str:
        """Return the robot, duration and perturbations."""
        return (
            f"{self.robot} in MuJoCo, {self.duration:g} s at 1000 Hz, "
            f"{len(self.perturbations)} perturbation(s)"
        ) + self.settings.differences()

    def run(self, options: RunOptions = PLAIN) -> ExperimentResult:
        """Simulate the robot standing under the perturbations."""
        run = simulate_standing(
            self.settings.robot,
            self.duration,
            perturbations=self.perturbations,
            gains=self.settings.wbc_gains,
            solver=self.solver(options),
            sensing=self.settings.sensing,
            options=options,
            world=self.settings.world,
        )
        metrics = {"robot": self.robot, **balance_metrics(run)}
        return ExperimentResult(self, (Run(self.name, run.log, metrics),))

    def figures(self, result: ExperimentResult, out_dir: Path) -> list[Path]:
        """Plot the CoM against its reference and the sole heights."""
        return [plot_balance(result.log, self.name, out_dir)] if result.log else []


def plot_balance(log: Mapping[str, np.ndarray], name: str, out_dir: Path) -> Path:
    """Plot the CoM against its reference and the sole heights of a balance run.

    The log's ``time`` [s], ``com`` and ``com_ref`` [m] and ``left_sole`` and
    ``right_sole`` positions [m] are drawn.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    t = log["time"]
    fig, (com, feet) = plt.subplots(2, 1, figsize=(10.0, 6.0), sharex=True)
    for i, axis in enumerate("xyz"):
        (line,) = com.plot(t, log["com"][:, i] - log["com"][0, i], label=f"c_{axis}")
        com.plot(t, log["com_ref"][:, i] - log["com"][0, i], "--", color=line.get_color())
    com.set_ylabel("CoM − start [m]\n(dashed: reference)")
    com.legend(ncol=3)
    com.set_title(f"{name}: whole-body balance in MuJoCo")
    for side in ("left", "right"):
        feet.plot(t, log[f"{side}_sole"][:, 2], label=f"{side} sole")
    feet.set_ylabel("sole height [m]")
    feet.set_xlabel("time [s]")
    feet.legend()
    for ax in (com, feet):
        ax.grid(True, alpha=0.3)
    return save_figure(fig, out_dir / "balance.png", 110)
