"""The top-level API: run a scenario in one call and keep, plot or save its result.

.. code-block:: python

    import footfall

    result = footfall.simulate("walk", robot="g1", duration=2.0, **{"plan.steps": 4})
    print(result.metrics["dcm_error_rms_m"])  # [m]; every key: footfall.METRICS
    result.save("out/walk-g1")  # metrics.json (with provenance), log.npz, figures

:func:`simulate` loads a built-in scenario or a TOML file through the same strict loader
as ``footfall simulate`` (an unknown or misspelled key is refused by name), with dotted
keys replacing the file's values before it is read, and runs it.
"""

from __future__ import annotations

import shlex
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from footfall._typing import FloatArray
from footfall.report import provenance, write_log, write_metrics
from footfall.scenarios.experiment import (
    PLAIN,
    Experiment,
    ExperimentResult,
    RunOptions,
    load_experiment,
    open_scenario_file,
)
from footfall.scenarios.registry import experiment_kind


@dataclass(frozen=True)
class LoadedScenario:
    """A scenario read for a run: the experiment and the tables it was read from.

    Attributes
    ----------
    source
        The built-in name or file path, as given.
    experiment
        The loaded experiment (its ``duration`` already replaced if asked).
    tables
        The file's parsed tables with the overrides applied: what the experiment read.
    """

    source: str
    experiment: Experiment
    tables: Mapping[str, Any]

    @property
    def robot(self) -> str | None:
        """Return the robot's name, None for a point-mass kind."""
        robot = getattr(self.experiment, "robot", None)
        return robot if isinstance(robot, str) else None

    @property
    def seed(self) -> int | None:
        """Return the seed of the experiment's random noise (None: nothing random)."""
        settings = getattr(self.experiment, "settings", None)
        sensing = getattr(settings, "sensing", None)
        return getattr(sensing, "seed", None)


def load(
    scenario: str | Path,
    robot: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    duration: float | None = None,
) -> LoadedScenario:
    """Read a scenario by built-in name or path, with dotted-key ``overrides``.

    Parameters
    ----------
    scenario
        A built-in name (``footfall scenarios``) or a TOML file's path.
    robot
        Whole-body kinds: a built-in robot or a description file's path (None: the
        scenario's); point-mass kinds refuse one.
    overrides
        Dotted key → value, replacing the file's before it is read, e.g.
        ``{"plan.steps": 4, "robots.g1.plan.step_length": 0.15}``.
    duration
        Simulated time [s] instead of the scenario's.

    Raises
    ------
    ScenarioError
        The file is missing or malformed, a key unknown (named, with the nearest known
        one) or ill-typed, or a robot given to a point-mass kind.
    """
    kind, file = open_scenario_file(scenario, overrides)
    experiment = load_experiment(experiment_kind(kind), scenario, file, robot)
    if duration is not None:
        experiment = experiment.with_duration(duration)
    return LoadedScenario(str(scenario), experiment, file.data)


@dataclass(frozen=True)
class Result:
    """What :func:`simulate` returns: the run's metrics and log, and how it was made.

    Attributes
    ----------
    scenario
        The scenario as loaded (experiment and resolved tables).
    outcome
        The experiment's result (its runs; several for a scenario with variants).
    provenance
        Scenario, robot, versions, git revision, seed, wall time and command
        (:func:`footfall.report.provenance`); ``metrics.json`` holds it.
    """

    scenario: LoadedScenario
    outcome: ExperimentResult
    provenance: dict[str, Any]

    @property
    def metrics(self) -> dict[str, Any]:
        """Return the metrics: name → value (units in the name; meanings: ``footfall.METRICS``).

        A scenario with variants gives ``{variant: its metrics}`` and ``fell`` (any fell).
        """
        return self.outcome.metrics

    @property
    def log(self) -> dict[str, FloatArray]:
        """Return the log: name → array, one row per control tick (variants prefixed)."""
        return self.outcome.log

    def plot(self, out_dir: str | Path) -> list[Path]:
        """Draw the scenario kind's figures into ``out_dir``; return their paths."""
        return self.outcome.figures(Path(out_dir))

    def save(self, out_dir: str | Path, plots: bool = True) -> list[Path]:
        """Write ``metrics.json`` (with provenance), ``log.npz`` and the figures.

        Returns the paths written, the video's included if the run recorded one.
        """
        folder = Path(out_dir)
        written = [
            write_metrics(self.metrics, folder, self.provenance),
            write_log(self.log, folder),
        ]
        if plots:
            written += self.plot(folder)
        video = self.metrics.get("video")
        if isinstance(video, str):
            written.append(Path(video))
        return written


def run(loaded: LoadedScenario, options: RunOptions = PLAIN, command: str | None = None) -> Result:
    """Run a loaded scenario; ``command`` is recorded in the provenance (default: argv)."""
    start = time.perf_counter()
    outcome = loaded.experiment.run(options)
    wall = time.perf_counter() - start
    made = provenance(
        loaded.source,
        loaded.tables,
        loaded.robot,
        loaded.seed,
        wall,
        command if command is not None else shlex.join(sys.argv),
    )
    return Result(loaded, outcome, made)


def simulate(
    scenario: str | Path,
    robot: str | None = None,
    *,
    overrides: Mapping[str, Any] | None = None,
    duration: float | None = None,
    solver: str | None = None,
    video: str | Path | None = None,
    viewer: bool = False,
    progress: bool | Callable[[float], None] = False,
    **dotted: Any,
) -> Result:
    """Run a scenario and return its :class:`Result` (``.metrics``, ``.log``, ``.plot``, ``.save``).

    Parameters
    ----------
    scenario
        A built-in name (``footfall scenarios``) or a TOML file's path.
    robot
        Whole-body kinds: a built-in robot or a description file (None: the scenario's).
    overrides
        Dotted key → value replacing the file's, e.g. ``{"plan.steps": 4}``.
    duration
        Simulated time [s] instead of the scenario's.
    solver
        Whole-body kinds: the QP backend's name instead of the scenario's.
    video
        Whole-body kinds: record an MP4 here (where an offscreen renderer exists).
    viewer
        Whole-body kinds: MuJoCo's interactive viewer (needs a display).
    progress
        True: print progress with the real-time factor and time left; or a callback
        told the share done.
    **dotted
        More overrides, as keywords: top-level keys (``dt=5e-4``) or, through
        ``**{"plan.step_length": 0.2}``, dotted ones.

    Raises
    ------
    ScenarioError
        See :func:`load`: unknown keys are refused by name.
    """
    from footfall.progress import RunProgress

    given = {**(overrides or {}), **dotted}
    loaded = load(scenario, robot, given, duration)
    reporter = RunProgress(loaded.experiment.duration) if progress is True else progress or None
    options = RunOptions(
        progress=reporter,
        viewer=viewer,
        video=None if video is None else Path(video),
        solver=solver,
    )
    call = ", ".join(
        [repr(str(scenario))]
        + ([f"robot={robot!r}"] if robot else [])
        + ([f"duration={duration!r}"] if duration is not None else [])
        + ([f"solver={solver!r}"] if solver else [])
        + ([f"overrides={given!r}"] if given else [])
    )
    result = run(loaded, options, f"footfall.simulate({call})")
    if isinstance(reporter, RunProgress):
        reporter.done()
    return result
