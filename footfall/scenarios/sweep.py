"""Sweeps: one scenario run over a grid or a list of overrides, its metrics in one table.

A sweep file is strict TOML::

    name = "dcm-gain"                   # default: the file's stem
    description = "..."
    scenario = "point-mass-lean"        # built-in name, or a path (relative to this file)
    robots = ["talos", "g1"]            # whole-body kinds only; default: the scenario's
    duration = 4.0                      # [s] replaces the scenario's (optional)
    metric = "dcm_error_rms_m"          # what the figure plots (default: the first number)

    [grid]                              # every combination, the last key varying fastest
    "control.dcm_gain" = [2.0, 3.0, 4.0]
    "perturbation[0].force" = [[0.0, 150.0, 0.0], [0.0, 300.0, 0.0]]

or, instead of ``[grid]``, a list of cases, each a table of overrides::

    [[case]]
    "control.dcm_gain" = 2.0
    "model.mass" = 55.0

A key is a dotted path into the scenario file's tables; ``name[i]`` (or ``name.i``) picks
the i-th table of an array of tables (``[[perturbation]]``). Each case is the scenario file with its
overrides written in, read by the scenario's own strict loader: a misspelled key is refused
by name before anything runs. The cases (robots outermost) run on an
:class:`~footfall.scenarios.engine.Engine`; the results keep the cases' order, so a sweep
gives the same numbers serially, on local processes or on a Dask cluster.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
import re
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from footfall.errors import FootfallError, ScenarioError
from footfall.scenarios.common import read_scenario_file
from footfall.scenarios.config import Table
from footfall.scenarios.engine import Engine, SerialEngine
from footfall.scenarios.experiment import Experiment, load_experiment, open_scenario_file
from footfall.scenarios.registry import experiment_kind

_SEGMENT = re.compile(r"([A-Za-z0-9_-]+)((?:\[\d+\])*)")
_INDEX = re.compile(r"\[(\d+)\]")


def builtin_sweeps() -> list[str]:
    """Return the names of the sweep files shipped with footfall."""
    folder = resources.files("footfall.scenarios") / "sweeps"
    return sorted(
        p.name.removesuffix(".toml") for p in folder.iterdir() if p.name.endswith(".toml")
    )


def normalize_key(key: str) -> str:
    """Return a sweep key in the dotted form of :func:`~footfall.scenarios.config.with_overrides`.

    ``"perturbation[0].velocity_change"`` → ``"perturbation.0.velocity_change"``; both
    spellings are accepted.

    Raises
    ------
    ScenarioError
        The key is not dot-separated names, each optionally followed by ``[index]`` terms.
    """
    steps: list[str] = []
    for segment in key.split("."):
        match = _SEGMENT.fullmatch(segment)
        if match is None:
            raise ScenarioError(
                f"sweep key {key!r}: {segment!r} is not a name optionally followed by [index]"
            )
        steps.append(match.group(1))
        steps += _INDEX.findall(match.group(2))
    return ".".join(steps)


def _value_text(value: Any) -> str:
    """Return a swept value as the table and labels show it (JSON for lists and tables)."""
    if isinstance(value, (list, dict)):
        return json.dumps(value)
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


@dataclass(frozen=True)
class SweepCase:
    """One case of a sweep: its robot (None: the scenario's) and its overrides, loaded.

    ``overrides`` are (dotted key, value) pairs in the sweep file's order.
    """

    index: int
    robot: str | None
    overrides: tuple[tuple[str, Any], ...]
    experiment: Experiment

    @property
    def label(self) -> str:
        """Return e.g. ``"g1 control.dcm_gain=3"`` (the scenario's name if nothing varies)."""
        return _case_label(self.robot, self.overrides) or self.experiment.name


def _case_label(robot: str | None, overrides: Sequence[tuple[str, Any]]) -> str:
    parts = [] if robot is None else [robot]
    parts += [f"{key}={_value_text(value)}" for key, value in overrides]
    return " ".join(parts)


@dataclass(frozen=True)
class Sweep:
    """A sweep file, read: its header, the scenario it varies and its cases, loaded.

    Attributes
    ----------
    name, description
        The sweep's, from its file.
    scenario
        The base scenario as the file names it.
    keys
        The swept dotted keys, in the file's order.
    metric
        The metric the figure plots (None: the first numeric one).
    cases
        Robots outermost, then the grid (last key fastest) or the listed cases.
    """

    name: str
    description: str
    scenario: str
    keys: tuple[str, ...]
    metric: str | None
    cases: tuple[SweepCase, ...]


def _flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Return ``{dotted key: value}``; sub-tables (unquoted dotted TOML keys) are descended."""
    flat: dict[str, Any] = {}
    for key, value in table.items():
        path = f"{prefix}.{key}" if prefix else key
        if isinstance(value, dict):
            flat.update(_flatten(value, path))
        else:
            flat[path] = value
    return flat


def _resolve_scenario(scenario: str, folder: Path | None) -> str | Path:
    """Return a scenario path relative to the sweep file's folder, or a built-in name."""
    if folder is not None and not Path(scenario).is_absolute():
        beside = folder / scenario
        if scenario.endswith(".toml") or beside.exists():
            return beside
    return scenario


def _override_sets(root: Table) -> tuple[tuple[str, ...], list[dict[str, Any]]]:
    """Return the swept keys and one {key: value} per case from ``[grid]`` or ``[[case]]``."""
    if root.has("grid") and root.has("case"):
        raise ScenarioError("give a [grid] or [[case]] tables, not both")
    if root.has("grid"):
        grid = _flatten(root.get("grid", dict))
        for key, values in grid.items():
            if not isinstance(values, list) or not values:
                raise ScenarioError(
                    f"'grid.{key}' must be a non-empty list of values, got {values!r}"
                )
        keys = tuple(grid)
        return keys, [
            dict(zip(keys, combo, strict=True)) for combo in itertools.product(*grid.values())
        ]
    if root.has("case"):
        items = root.get("case", list)
        cases = []
        for i, item in enumerate(items):
            if not isinstance(item, dict):
                raise ScenarioError(f"'case[{i}]' must be a table of overrides")
            cases.append(_flatten(item))
        keys = tuple(dict.fromkeys(key for case in cases for key in case))
        return keys, cases
    return (), [{}]


def load_sweep(source: str | Path) -> Sweep:
    """Read a sweep file (a path, or a built-in name from :func:`builtin_sweeps`).

    Every case is loaded here, through its kind's strict loader, so a bad key or value is
    refused, with the case that has it, before any simulation runs.

    Raises
    ------
    ScenarioError
        The sweep file is missing or malformed (an unknown key, a grid value that is not a
        list), an override has no place in the scenario, or a case does not load.
    """
    path = Path(source)
    if path.suffix != ".toml" and not path.exists():
        resource = resources.files("footfall.scenarios") / "sweeps" / f"{source}.toml"
        if not resource.is_file():
            raise ScenarioError(
                f"unknown sweep {str(source)!r}: not a file, and the built-in ones are "
                f"{', '.join(builtin_sweeps())}"
            )
        path = Path(str(resource))
    data, folder = read_scenario_file(path)
    root = Table(data, "")
    with _named(f"sweep {source}"):
        name = root.get("name", str, path.stem)
        description = root.get("description", str, "")
        scenario = root.get("scenario", str)
        robots: list[Any] = root.get("robots", list, [None])
        if not robots or not all(r is None or isinstance(r, str) for r in robots):
            raise ScenarioError("'robots' must be a non-empty list of names")
        duration = root.get("duration", float, math.nan)
        if not math.isnan(duration) and not duration > 0.0:
            raise ScenarioError(f"'duration' must be positive, got {duration}")
        metric = root.get("metric", str, "") or None
        keys, override_sets = _override_sets(root)
        root.finish()

    scenario_source = _resolve_scenario(scenario, folder)
    cases: list[SweepCase] = []
    for robot, overrides in itertools.product(robots, override_sets):
        index = len(cases)
        pairs = tuple(overrides.items())
        with _named(f"sweep {source}, case {index} ({_case_label(robot, pairs) or scenario})"):
            dotted = {normalize_key(key): value for key, value in pairs}
            kind, file = open_scenario_file(scenario_source, dotted)
            experiment = load_experiment(experiment_kind(kind), scenario, file, robot)
            if not math.isnan(duration):
                experiment = experiment.with_duration(duration)
        cases.append(SweepCase(index, robot, pairs, experiment))
    return Sweep(name, description, scenario, keys, metric, tuple(cases))


@contextmanager
def _named(what: str) -> Iterator[None]:
    """Prefix a ScenarioError raised inside with ``what`` (the sweep file, or a case)."""
    try:
        yield
    except ScenarioError as error:
        raise ScenarioError(f"{what}: {error}") from error


@dataclass(frozen=True)
class CaseResult:
    """A case's outcome: its metrics, or the footfall error that stopped it.

    ``wall_s`` is the time the case took where it ran [s]; it is not in the table, whose
    numbers do not depend on where or how fast the cases ran.
    """

    case: SweepCase
    metrics: dict[str, Any] | None
    error: str | None
    wall_s: float

    def summary(self, metric: str | None = None) -> str:
        """Return e.g. ``"ok, dcm_error_rms_m = 0.0105"``, ``"fell"`` or the error."""
        if self.metrics is None:
            return f"failed: {self.error}"
        text = "fell" if self.metrics.get("fell") else "ok"
        value = _scalars(self.metrics).get(metric) if metric else None
        if _is_number(value):
            text += f", {metric} = {value:.4g}"
        return text


@dataclass(frozen=True)
class _Outcome:
    metrics: dict[str, Any] | None
    error: str | None
    wall_s: float


def _run_case(experiment: Experiment) -> _Outcome:
    """Run one case where the engine put it (module level: pickled by reference)."""
    start = time.perf_counter()
    try:
        metrics: dict[str, Any] | None = experiment.run().metrics
        error = None
    except FootfallError as failure:  # a bad gain can make a plan infeasible: one row
        metrics, error = None, f"{type(failure).__name__}: {failure}"
    return _Outcome(metrics, error, time.perf_counter() - start)


@dataclass(frozen=True)
class SweepResult:
    """Every case's result, in the sweep's order."""

    sweep: Sweep
    cases: tuple[CaseResult, ...]

    def rows(self) -> list[dict[str, Any]]:
        """Return one flat row per case: ``case``, ``robot``, the swept keys, the metrics.

        Nested metrics (one run per variant) are flattened to ``variant.key``; lists and
        per-step tables are left out (they are in ``sweep.json``). A swept list value is
        shown as JSON. ``robot`` appears if the sweep names robots, ``error`` if a case failed.
        """
        with_robot = any(c.case.robot is not None for c in self.cases)
        with_error = any(c.error is not None for c in self.cases)
        rows = []
        for result in self.cases:
            row: dict[str, Any] = {"case": result.case.index}
            if with_robot:
                row["robot"] = result.case.robot
            overrides = dict(result.case.overrides)
            for key in self.sweep.keys:
                value = overrides.get(key)
                row[key] = json.dumps(value) if isinstance(value, (list, dict)) else value
            if with_error:
                row["error"] = result.error
            row.update(_scalars(result.metrics or {}))
            rows.append(row)
        return rows

    def columns(self) -> list[str]:
        """Return the table's columns: every row's keys, in order of first appearance."""
        return list(dict.fromkeys(key for row in self.rows() for key in row))

    def write(self, out_dir: Path) -> list[Path]:
        """Write ``sweep.csv``, ``sweep.parquet`` (if pyarrow is installed) and ``sweep.json``.

        ``sweep.json`` holds each case's overrides and full metrics (lists included).
        """
        out_dir.mkdir(parents=True, exist_ok=True)
        rows, columns = self.rows(), self.columns()
        csv_path = out_dir / "sweep.csv"
        with csv_path.open("w", newline="") as stream:
            writer = csv.DictWriter(stream, columns, restval="")
            writer.writeheader()
            writer.writerows([{k: ("" if v is None else v) for k, v in r.items()} for r in rows])
        written = [csv_path]
        parquet = _write_parquet(rows, columns, out_dir / "sweep.parquet")
        if parquet is not None:
            written.append(parquet)
        json_path = out_dir / "sweep.json"
        record = {
            "sweep": self.sweep.name,
            "description": self.sweep.description,
            "scenario": self.sweep.scenario,
            "cases": [
                {
                    "case": c.case.index,
                    "robot": c.case.robot,
                    "overrides": dict(c.case.overrides),
                    "metrics": c.metrics,
                    "error": c.error,
                }
                for c in self.cases
            ],
        }
        json_path.write_text(json.dumps(record, indent=2) + "\n")
        written.append(json_path)
        return written

    def numeric_metrics(self) -> list[str]:
        """Return the metric columns that hold numbers (bools excepted)."""
        fixed = {"case", "robot", "error", *self.sweep.keys}
        rows = self.rows()
        return [
            column
            for column in self.columns()
            if column not in fixed
            and any(_is_number(row.get(column)) for row in rows)
            and all(row.get(column) is None or _is_number(row.get(column)) for row in rows)
        ]

    def plot(self, out_dir: Path, metric: str | None = None) -> Path:
        """Plot ``metric`` (default: the sweep's, else the first numeric one) per case.

        The first swept key is the abscissa (its values, or their positions if they are not
        numbers); each combination of the robot and the other keys is one line. Cases that
        fell are marked with a cross; failed ones are left out.

        Raises
        ------
        ScenarioError
            ``metric`` is not a numeric metric of this sweep.
        """
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        choices = self.numeric_metrics()
        chosen = metric or self.sweep.metric or (choices[0] if choices else None)
        if chosen not in choices:
            raise ScenarioError(
                f"sweep {self.sweep.name}: no numeric metric {chosen!r}; choose from {choices}"
            )
        rows = self.rows()
        x_key = (
            self.sweep.keys[0] if self.sweep.keys else ("robot" if "robot" in rows[0] else "case")
        )
        x_values = list(dict.fromkeys(row[x_key] for row in rows))
        numeric_x = all(_is_number(v) for v in x_values)
        others = [k for k in ("robot", *self.sweep.keys) if k in rows[0] and k != x_key]
        series: dict[str, list[dict[str, Any]]] = {}
        for row in rows:
            label = ", ".join(f"{k}={_value_text(row[k])}" for k in others) if others else chosen
            series.setdefault(label, []).append(row)
        figure, axes = plt.subplots(figsize=(7.0, 4.5))
        for label, members in series.items():
            xs = [row[x_key] if numeric_x else x_values.index(row[x_key]) for row in members]
            ys = [
                float(row[chosen]) if _is_number(row.get(chosen)) else math.nan for row in members
            ]
            (line,) = axes.plot(xs, ys, marker="o", label=label)
            fell = [(x, y) for x, y, row in zip(xs, ys, members, strict=True) if row.get("fell")]
            if fell:
                axes.plot(*zip(*fell, strict=True), "x", color=line.get_color(), markersize=12)
        if not numeric_x:
            axes.set_xticks(range(len(x_values)), [_value_text(v) for v in x_values])
        axes.set_xlabel(x_key)
        axes.set_ylabel(chosen)
        fell_any = any(row.get("fell") for row in rows)
        axes.set_title(f"{self.sweep.name}: {self.sweep.scenario}{' (× fell)' if fell_any else ''}")
        axes.grid(True, alpha=0.3)
        if len(series) > 1:
            axes.legend(fontsize="small")
        figure.tight_layout()
        out_dir.mkdir(parents=True, exist_ok=True)
        path = out_dir / "sweep.png"
        figure.savefig(path, dpi=120)
        plt.close(figure)
        return path


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _scalars(metrics: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Return the scalar metrics (numbers, bools, strings, None), nested ones dotted."""
    flat: dict[str, Any] = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            if key != "per_step":
                flat.update(_scalars(value, f"{name}."))
        elif value is None or isinstance(value, (bool, int, float, str)):
            flat[name] = value
    return flat


def _write_parquet(rows: list[dict[str, Any]], columns: list[str], path: Path) -> Path | None:
    """Write the table as Parquet if pyarrow is installed; return its path, or None."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    data: dict[str, list[Any]] = {}
    for column in columns:
        values = [row.get(column) for row in rows]
        if any(isinstance(v, float) for v in values) and all(
            v is None or _is_number(v) for v in values
        ):
            values = [None if v is None else float(v) for v in values]  # one type per column
        data[column] = values
    pq.write_table(pa.table(data), path)
    return path


CaseFinished = Callable[[CaseResult, int, int], None]
"""Told a finished case's result, how many cases have finished and how many there are."""


def run_sweep(
    sweep: Sweep, engine: Engine | None = None, finished: CaseFinished | None = None
) -> SweepResult:
    """Run every case of ``sweep`` on ``engine`` (default: serially, here).

    ``finished`` is told about each case as it finishes (in finishing order); the result
    lists the cases in the sweep's order whatever the engine.
    """
    engine = engine or SerialEngine()
    done = 0

    def record(index: int, outcome: _Outcome) -> None:
        nonlocal done
        done += 1
        if finished is not None:
            finished(_result(sweep.cases[index], outcome), done, len(sweep.cases))

    outcomes = engine.map(_run_case, [case.experiment for case in sweep.cases], record)
    return SweepResult(
        sweep, tuple(_result(c, o) for c, o in zip(sweep.cases, outcomes, strict=True))
    )


def _result(case: SweepCase, outcome: _Outcome) -> CaseResult:
    return CaseResult(case, outcome.metrics, outcome.error, outcome.wall_s)
