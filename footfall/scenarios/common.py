"""What scenario files share: reading, terrain, plans, gaits, perturbations, metrics."""

from __future__ import annotations

import math
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import FootfallError, ScenarioError
from footfall.footsteps import (
    CraterTerrain,
    FiniteFootGait,
    FlatTerrain,
    Footstep,
    Gait,
    HeightMapTerrain,
    PathSegment,
    PointFootGait,
    StairsTerrain,
    SteppingStonesTerrain,
    Terrain,
    segmented_walk,
    turning_walk,
)
from footfall.scenarios.config import Table
from footfall.sim import ForceRamp, ForceWindow, Perturbation, Push

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

KINDS = ("walking", "running", "transition", "balance", "whole-body-walk")
"""The values of a scenario file's ``kind`` key (default walking)."""

RECOVERY_TOLERANCE = 0.02
"""Foothold distance from the plan [m] below which a step counts as back on the plan."""


def builtin_scenarios() -> list[str]:
    """Return the names of the scenarios shipped with footfall."""
    folder = resources.files("footfall.scenarios") / "data"
    return sorted(
        p.name.removesuffix(".toml") for p in folder.iterdir() if p.name.endswith(".toml")
    )


def read_scenario_file(source: str | Path) -> tuple[dict[str, object], Path | None]:
    """Return the parsed TOML of a built-in name or a file, and the file's folder."""
    path = Path(source)
    if path.suffix == ".toml" or path.exists():
        try:
            return tomllib.loads(path.read_text()), path.parent
        except FileNotFoundError as error:
            raise ScenarioError(f"no scenario file {path}") from error
        except tomllib.TOMLDecodeError as error:
            raise ScenarioError(f"{path} is not valid TOML: {error}") from error
    resource = resources.files("footfall.scenarios") / "data" / f"{source}.toml"
    if not resource.is_file():
        raise ScenarioError(
            f"unknown scenario {str(source)!r}: not a file, and the built-in ones are "
            f"{', '.join(builtin_scenarios())}"
        )
    return tomllib.loads(resource.read_text()), None


def terrain_from(table: Table, folder: Path | None) -> Terrain:
    """Return the terrain of a ``[terrain]`` table."""
    kind = table.choice("type", ("flat", "stairs", "crater", "heightmap", "stones"))
    terrain: Terrain
    if kind == "flat":
        terrain = FlatTerrain(table.get("elevation", float, 0.0))
    elif kind == "stairs":
        terrain = StairsTerrain.from_rises(
            table.get("first_edge", float), table.get("tread", float), table.numbers("rises")
        )
    elif kind == "stones":
        stones = table.get("stones", list)
        terrain = SteppingStonesTerrain(
            np.array(stones, dtype=float), table.get("pit", float, -1.0)
        )
    elif kind == "crater":
        default = CraterTerrain()
        terrain = CraterTerrain(
            center=table.vector("center", 2, default.center),  # type: ignore[arg-type]
            rim=table.get("rim", float, default.rim),
            floor=table.get("floor", float, default.floor),
            rim_radius=table.get("rim_radius", float, default.rim_radius),
            outer_radius=table.get("outer_radius", float, default.outer_radius),
        )
    else:
        file = Path(table.get("file", str))
        if not file.is_absolute() and folder is not None:
            file = folder / file
        try:
            data = np.load(file)
        except OSError as error:
            raise ScenarioError(
                f"cannot read height map 'terrain.file' = {file}: {error}"
            ) from error
        terrain = HeightMapTerrain(data["x"], data["y"], data["heights"])
    table.finish()
    return terrain


def perturbation_from(table: Table) -> Perturbation:
    """Return the perturbation of one ``[[perturbation]]`` table."""
    kind = table.choice("type", ("force", "ramp", "push"))
    perturbation: Perturbation
    if kind == "push":
        perturbation = Push(table.get("time", float), np.array(table.vector("velocity_change", 3)))
    else:
        start, end = table.get("start", float), table.get("end", float)
        force = np.array(table.vector("force", 3))
        perturbation = (
            ForceWindow(start, end, force) if kind == "force" else ForceRamp(start, end, force)
        )
    table.finish()
    return perturbation


def perturbations_from(items: list[Any], path: str = "perturbation") -> tuple[Perturbation, ...]:
    """Return the perturbations of an array of ``[[perturbation]]`` tables at ``path``."""
    return tuple(perturbation_from(Table(item, f"{path}[{i}]")) for i, item in enumerate(items))


def plan_from(
    table: Table,
    terrain: Terrain,
    step_width: float | None = None,
    start: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> tuple[Footstep, ...]:
    """Return the footsteps of a ``[plan]`` table, on the terrain.

    ``type`` is "straight", "turn" (``steps``, ``step_length``, ``turn_per_step_deg``) or
    "segments" (an array ``[[plan.segment]]`` of tables with ``steps``, ``step_length`` and
    ``turn_per_step_deg``: curves, straights and turns on the spot in a row). ``step_width``
    [m] and ``start`` (x [m], y [m], heading [rad]) are the defaults of the keys of the same
    names (a robot's stance width and where it stands).
    """
    kind = table.choice("type", ("straight", "turn", "segments"))
    width = (
        table.get("step_width", float)
        if step_width is None
        else table.get("step_width", float, step_width)
    )
    duration = table.get("step_duration", float)
    origin = table.vector("start", 3, start)
    footsteps: tuple[Footstep, ...]
    if kind == "segments":
        segments = []
        for i, item in enumerate(table.get("segment", list)):
            segment = Table(item, f"plan.segment[{i}]")
            segments.append(
                PathSegment(
                    segment.get("steps", int),
                    segment.get("step_length", float),
                    math.radians(segment.get("turn_per_step_deg", float, 0.0)),
                )
            )
            segment.finish()
        footsteps = segmented_walk(segments, width, duration, terrain, origin)  # type: ignore[arg-type]
    else:
        footsteps = turning_walk(
            steps=table.get("steps", int),
            step_length=table.get("step_length", float),
            step_width=width,
            step_duration=duration,
            turn_per_step=math.radians(table.get("turn_per_step_deg", float, 0.0))
            if kind == "turn"
            else 0.0,
            terrain=terrain,
            start=origin,  # type: ignore[arg-type]
        )
    table.finish()
    return footsteps


def gait_from(table: Table) -> Gait:
    """Return the gait of a ``[gait]`` table: point feet or finite feet."""
    kind = table.choice("type", ("point_foot", "finite_foot"))
    gait: Gait
    if kind == "point_foot":
        gait = PointFootGait(table.get("final_duration", float, 0.5))
    else:
        gait = table.numbers_into(FiniteFootGait())
    table.finish()
    return gait


def recovery_steps(
    placed_times: FloatArray, errors: FloatArray, last_perturbation: float | None
) -> int | None:
    """Return the steps after the last perturbation until all later footholds are on plan."""
    if last_perturbation is None:
        return 0
    after = errors[placed_times > last_perturbation]
    outside = np.nonzero(after > RECOVERY_TOLERANCE)[0]
    if outside.size == 0:
        return 0
    if outside[-1] == after.size - 1:
        return None  # still off the plan at the end
    return int(outside[-1]) + 1


def open_scenario(source: str | Path, kind: str) -> tuple[Table, Path | None]:
    """Return the root table of a scenario of ``kind``, and the file's folder.

    Raises
    ------
    ScenarioError
        The file is missing, malformed or of another kind.
    """
    data, folder = read_scenario_file(source)
    root = Table(data, "")
    found = root.choice("kind", KINDS, "walking")
    if found != kind:
        raise ScenarioError(f"{source} is a {found} scenario, not a {kind} one")
    return root, folder


@contextmanager
def scenario_errors(source: str | Path) -> Iterator[None]:
    """Report bad values found while building a scenario as a ScenarioError naming it."""
    try:
        yield
    except ScenarioError:
        raise
    except FootfallError as error:
        raise ScenarioError(f"scenario {source}: {error}") from error
