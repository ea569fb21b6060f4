"""The experiment protocol: every scenario kind is one class that loads, runs and plots.

A scenario file's ``kind`` names an :class:`Experiment` subclass in
:data:`footfall.scenarios.registry.KINDS`. The class reads its tables (:meth:`Experiment.load`,
strict: unknown keys are refused by name), says in one line what it will run
(:meth:`Experiment.summary`), runs with a progress callback (:meth:`Experiment.run`) and
returns one :class:`ExperimentResult`: one or more :class:`Run` (log, metrics), whose
figures it draws (:meth:`Experiment.figures`). The command line and the report know no
kind by name: they dispatch through this protocol, so a new kind is one new file plus one
registry line.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, ClassVar, TypeVar

from footfall._checks import as_positive_duration
from footfall._typing import FloatArray
from footfall.errors import InvalidDurationError, ScenarioError
from footfall.scenarios.common import read_scenario_file, scenario_errors
from footfall.scenarios.config import Table, with_overrides
from footfall.sim import Perturbation

MAX_TIME_STEP = 0.01
"""Longest time step [s] of a point-mass simulation: ten ticks per 0.1 s, the shortest
stance or double support of the thesis's gaits (its own runs tick at 1 ms)."""

Progress = Callable[[float], None]
"""Told the share of a run done, in [0, 1], about every simulated 0.5 s."""

E = TypeVar("E", bound="Experiment")
PE = TypeVar("PE", bound="PerturbedExperiment")


@dataclass(frozen=True)
class RunOptions:
    """How to run an experiment, beside what its scenario says.

    Attributes
    ----------
    progress
        Called with the share done.
    viewer
        Whole-body kinds: show MuJoCo's interactive viewer (needs a display).
    video
        Whole-body kinds: record an MP4 at this path where an offscreen renderer exists.
    solver
        Whole-body kinds: the QP backend by name, replacing the scenario's ``[wbc] solver``.
    """

    progress: Progress | None = None
    viewer: bool = False
    video: Path | None = None
    solver: str | None = None


PLAIN = RunOptions()
"""No progress output, no viewer, no video."""


@dataclass(frozen=True)
class Run:
    """One simulated run: its name, log (name → array, one row per tick) and metrics."""

    name: str
    log: dict[str, FloatArray]
    metrics: dict[str, Any]


@dataclass(frozen=True)
class ExperimentResult:
    """What an experiment returns: its runs (one, or one per variant of a scenario)."""

    experiment: Experiment
    runs: tuple[Run, ...]

    @property
    def metrics(self) -> dict[str, Any]:
        """Metrics of the single run, or ``{run name: metrics}`` with ``fell`` = any fell."""
        if len(self.runs) == 1:
            return dict(self.runs[0].metrics)
        merged: dict[str, Any] = {"fell": any(run.metrics["fell"] for run in self.runs)}
        merged.update({run.name: run.metrics for run in self.runs})
        return merged

    @property
    def log(self) -> dict[str, FloatArray]:
        """The single run's log, or every run's under ``<run name>__<key>``."""
        if len(self.runs) == 1:
            return dict(self.runs[0].log)
        return {f"{run.name}__{key}": value for run in self.runs for key, value in run.log.items()}

    def figures(self, out_dir: Path) -> list[Path]:
        """Draw the experiment's figures into ``out_dir``; return their paths."""
        return self.experiment.figures(self, out_dir)


@dataclass(frozen=True)
class ScenarioFile:
    """A parsed scenario file: its root table, folder (None if built in) and default name.

    ``data`` is what the root table reads: the file's tables with the overrides applied
    (what a run's provenance records).
    """

    root: Table
    folder: Path | None
    stem: str
    data: Mapping[str, Any]

    def header(self) -> tuple[str, str]:
        """Return the file's ``name`` (default: the file's stem) and ``description``."""
        return self.root.get("name", str, self.stem), self.root.get("description", str, "")


def open_scenario_file(
    source: str | Path, overrides: Mapping[str, Any] | None = None
) -> tuple[str, ScenarioFile]:
    """Return the ``kind`` (default "walking") and the parsed file of a name or path.

    ``overrides`` maps dotted keys to values that replace the file's
    (:func:`~footfall.scenarios.config.with_overrides`), e.g. ``{"plan.steps": 4}``.
    """
    data, folder = read_scenario_file(source)
    if overrides:
        data = with_overrides(data, overrides)
    root = Table(data, "")
    file = ScenarioFile(root, folder, Path(str(source)).stem, data)
    return root.get("kind", str, "walking"), file


@dataclass(frozen=True)
class Experiment(ABC):
    """A scenario of one kind, loaded and ready to run.

    Subclasses are frozen dataclasses that set the class attribute ``kind`` (and
    ``takes_robot`` if a robot may be chosen for them), and add their fields to these.

    Attributes
    ----------
    name, description
        The scenario's, from its file.
    duration
        Simulated time [s].
    """

    kind: ClassVar[str]
    takes_robot: ClassVar[bool] = False
    name: str
    description: str
    duration: float

    @classmethod
    @abstractmethod
    def load(cls: type[E], file: ScenarioFile, robot: str | None) -> E:
        """Read the scenario from its file (the root table, finished by the caller).

        ``robot`` is the robot of a kind that ``takes_robot`` (None: the file's).
        """

    @abstractmethod
    def summary(self) -> str:
        """Return one line saying what will run (robot, steps, duration, rate)."""

    @abstractmethod
    def run(self, options: RunOptions = PLAIN) -> ExperimentResult:
        """Simulate the scenario and compute its metrics."""

    @abstractmethod
    def figures(self, result: ExperimentResult, out_dir: Path) -> list[Path]:
        """Draw the figures of ``result`` into ``out_dir``; return their paths."""

    @classmethod
    def from_file(cls: type[E], source: str | Path, robot: str | None = None) -> E:
        """Read a scenario of this kind by built-in name or path.

        Raises
        ------
        ScenarioError
            The file is missing, malformed (the message names the key) or of another kind.
        """
        kind, file = open_scenario_file(source)
        if kind != cls.kind:
            raise ScenarioError(f"{source} is a {kind} scenario, not a {cls.kind} one")
        return load_experiment(cls, source, file, robot)

    @property
    def label(self) -> str:
        """Return the name of the run's output: the scenario's, with the robot's if any."""
        return self.name

    def with_duration(self: E, duration: float) -> E:
        """Return the scenario with another simulated time [s].

        Raises
        ------
        InvalidDurationError, NonFiniteValueError
            ``duration`` is not positive and finite.
        """
        changed = replace(self, duration=as_positive_duration(duration, "duration"))
        changed.check_times()
        return changed

    def check_times(self) -> None:
        """Raise unless the simulated time and, for a kind with one, the time step are sound.

        The time step is an attribute ``dt`` [s] (point-mass kinds read it from their
        file; whole-body ones tick at MuJoCo's 1 ms): positive, at most
        :data:`MAX_TIME_STEP`, and the duration at least one of it.

        Raises
        ------
        InvalidDurationError, NonFiniteValueError
            A duration or time step that is not positive and finite, a time step too
            long, or a duration shorter than one.
        """
        duration = as_positive_duration(self.duration, "duration")
        step = getattr(self, "dt", None)
        if step is None:
            return
        step = as_positive_duration(step, "dt")
        if step > MAX_TIME_STEP:
            raise InvalidDurationError(f"dt must be at most {MAX_TIME_STEP} s, got {step:g} s")
        if duration < step:
            raise InvalidDurationError(
                f"duration ({duration:g} s) must be at least one time step (dt = {step:g} s)"
            )


class PerturbedExperiment(Experiment):
    """An experiment whose scenario lists perturbations of the robot (forces, pushes).

    Push envelopes (:mod:`footfall.scenarios.push_envelope`) bisect pushes on any of them;
    the class says when to push, in which directions and up to which speed by default.
    """

    perturbations: tuple[Perturbation, ...]
    push_directions: ClassVar[tuple[str, ...] | None] = None
    """Directions of a push envelope by default (None: all ten)."""
    max_push_speed: ClassVar[float] = 3.0
    """Default upper end of a push envelope's bisection [m/s]."""

    @property
    @abstractmethod
    def mass(self) -> float:
        """Return the robot's mass [kg]: a push of Δv is an impulse m Δv."""

    @abstractmethod
    def push_moments(self, step: int | None, phases: Sequence[str] | None) -> dict[str, float]:
        """Return the push times [s] of an envelope by name (in footstep ``step``'s stance)."""

    def envelope_variants(self: PE) -> dict[str, PE]:
        """Return the variants a push envelope compares, by label (default: this one)."""
        return {"": self}

    def perturbed(self: PE, perturbations: tuple[Perturbation, ...], duration: float) -> PE:
        """Return the scenario with other perturbations and simulated time [s]."""
        # The field is a subclass's: mypy sees only the base's.
        return replace(self, perturbations=perturbations, duration=duration)  # type: ignore[call-arg]


def load_experiment(kind: type[E], source: str | Path, file: ScenarioFile, robot: str | None) -> E:
    """Load ``file`` as ``kind``; report bad values as ScenarioErrors naming ``source``.

    Raises
    ------
    ScenarioError
        Bad values, or a robot for a kind that takes none (a point mass).
    """
    if robot is not None and not kind.takes_robot:
        raise ScenarioError(
            f"a {kind.kind} scenario simulates a point mass; it takes no robot (got {robot!r})"
        )
    with scenario_errors(source):
        experiment = kind.load(file, robot)
        file.root.finish()
        experiment.check_times()
    return experiment
