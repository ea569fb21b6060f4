"""What scenario files share: reading, terrain, plans, gaits, controller parameters, metrics.

Each parameter set has one reader here, used by every kind that reads it, so a key means
the same and defaults to the same wherever it appears; a kind's own defaults (a robot's
mass, its reach) come in as the reader's ``base``.
"""

from __future__ import annotations

import math
import sys
import zipfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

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
from footfall.running import GaitDesign, RunningParameters
from footfall.scenarios.config import Table, merged_tables
from footfall.sim import ForceRamp, ForceWindow, Perturbation, Push
from footfall.walking import StepAdjustment, WalkingParameters

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

STEPS = (
    "A step is a footstep that moves along the plan: each advances step_length and turns "
    "turn_per_step_deg. A plan of `steps = N` (or segments of N in all) has N + 3 footsteps: "
    "the two the feet stand on at the start, the N steps, and a closing footstep that sets "
    "the feet side by side again, which is not counted."
)
"""How footfall counts steps: the plan's ``steps`` key, ``steps_taken``, summaries, docs."""


def planned_steps(footsteps: Sequence[Footstep]) -> int:
    """Return the steps of a walking plan (:data:`STEPS`): its footsteps less three."""
    return max(len(footsteps) - 3, 0)


def steps_landed(footsteps: Sequence[Footstep], placed: int) -> int:
    """Return the steps landed (:data:`STEPS`) when ``placed`` footsteps have touched down."""
    return min(max(placed - 2, 0), planned_steps(footsteps))


RECOVERY_TOLERANCE = 0.02
"""Foothold distance from the plan [m] below which a step counts as back on the plan."""


def builtin_scenarios() -> list[str]:
    """Return the names of the scenarios shipped with footfall."""
    folder = resources.files("footfall.scenarios") / "data"
    return sorted(
        p.name.removesuffix(".toml") for p in folder.iterdir() if p.name.endswith(".toml")
    )


def builtin_scenario_text(name: str) -> str:
    """Return the TOML text of the built-in scenario ``name`` (to copy and edit).

    Raises
    ------
    ScenarioError
        No such built-in scenario; the message lists them.
    """
    resource = resources.files("footfall.scenarios") / "data" / f"{name}.toml"
    if not resource.is_file():
        raise ScenarioError(
            f"unknown scenario {name!r}; the built-in ones are {', '.join(builtin_scenarios())}"
        )
    return resource.read_text()


BASE_KEY = "base"
"""A scenario file's key naming the scenario it changes (a built-in name or a file)."""

MAX_BASE_DEPTH = 8
"""Most scenarios in a chain of ``base`` keys."""


def read_scenario_file(
    source: str | Path, chain: tuple[str, ...] = ()
) -> tuple[dict[str, object], Path | None]:
    """Return the parsed TOML of a built-in name or a file, and the file's folder.

    A file is taken where ``source`` names one; a name without a suffix that names no
    file is a built-in scenario, even where the working directory holds a folder of that
    name (an output folder, say). A file with a ``base`` key (a built-in name, or a file
    beside it) is that scenario with this file's keys replacing its own, sub-tables key
    by key (:func:`~footfall.scenarios.config.merged_tables`); its ``name`` and
    ``description`` are this file's. ``chain``: the files whose bases are being read.

    Raises
    ------
    ScenarioError
        No such file or built-in scenario, a folder given as the scenario, a file that is
        not UTF-8 TOML, or ``base`` chains that loop or run deeper than
        :data:`MAX_BASE_DEPTH`.
    """
    data, folder = _read_one(source)
    if BASE_KEY not in data:
        return data, folder
    base = data.pop(BASE_KEY)
    if not isinstance(base, str):
        raise ScenarioError(f"'{BASE_KEY}' must be a scenario's name or file, got {base!r}")
    chain = (*chain, str(source))
    if base in chain or len(chain) >= MAX_BASE_DEPTH:
        raise ScenarioError(
            f"'{BASE_KEY}' chain {' -> '.join((*chain, base))} loops or is longer than "
            f"{MAX_BASE_DEPTH}"
        )
    beside = None if folder is None else folder / base
    under, under_folder = read_scenario_file(
        beside if beside is not None and beside.is_file() else base, chain
    )
    under.pop("name", None)
    under.pop("description", None)
    return merged_tables(under, data), under_folder if folder is None else folder


def _read_one(source: str | Path) -> tuple[dict[str, object], Path | None]:
    """Return one scenario file's parsed TOML (its ``base`` unresolved) and its folder."""
    path = Path(source)
    builtin = resources.files("footfall.scenarios") / "data" / f"{source}.toml"
    if path.suffix != ".toml" and not path.is_file() and builtin.is_file():
        return tomllib.loads(builtin.read_text()), None
    if path.is_dir():
        raise ScenarioError(f"scenario {path} is a folder; a scenario is a .toml file or a name")
    if path.suffix == ".toml" or path.exists():
        try:
            return tomllib.loads(path.read_text()), path.parent
        except FileNotFoundError as error:
            raise ScenarioError(f"no scenario file {path}") from error
        except (OSError, UnicodeDecodeError) as error:
            raise ScenarioError(f"cannot read scenario file {path}: {error}") from error
        except tomllib.TOMLDecodeError as error:
            raise ScenarioError(f"{path} is not valid TOML: {error}") from error
    raise ScenarioError(
        f"unknown scenario {str(source)!r}: not a file, and the built-in ones are "
        f"{', '.join(builtin_scenarios())}"
    )


HEIGHT_MAP_ARRAYS = ("x", "y", "heights")
"""The arrays of a height map file (``np.savez``): grid x [m] (nx,), y [m] (ny,), heights [m]
(nx, ny)."""


def height_map_from(file: Path) -> HeightMapTerrain:
    """Return the height map terrain of an ``.npz`` file holding :data:`HEIGHT_MAP_ARRAYS`.

    Raises
    ------
    ScenarioError
        The file is missing, unreadable, not an ``.npz`` archive of plain arrays (a text
        file, a truncated one), or lacks one of the arrays (a run's ``log.npz``, say).
    """
    wanted = ", ".join(HEIGHT_MAP_ARRAYS)
    where = f"height map 'terrain.file' = {file}"
    try:
        loaded = np.load(file, allow_pickle=False)
        if not isinstance(loaded, np.lib.npyio.NpzFile):
            raise ScenarioError(f"{where} is a single array, not an .npz archive of {wanted}")
        with loaded:
            held = sorted(loaded.files)
            arrays = [loaded[name] for name in HEIGHT_MAP_ARRAYS if name in held]
    except (OSError, EOFError, zipfile.BadZipFile) as error:
        raise ScenarioError(
            f"cannot read {where} ({error}); a height map is an .npz archive of {wanted}"
        ) from error
    except ValueError as error:  # numpy's answer to a text or pickle file
        if isinstance(error, ScenarioError):
            raise
        raise ScenarioError(
            f"{where} is not an .npz archive of plain arrays; a height map holds {wanted} "
            "(np.savez)"
        ) from error
    if len(arrays) < len(HEIGHT_MAP_ARRAYS):
        missing = [name for name in HEIGHT_MAP_ARRAYS if name not in held]
        raise ScenarioError(
            f"{where} lacks the arrays {missing}: a height map holds {wanted} (np.savez); "
            f"this file holds {held[:10]}{' ...' if len(held) > 10 else ''}"
        )
    try:
        return HeightMapTerrain(*arrays)
    except FootfallError as error:
        raise ScenarioError(f"{where}: {error}") from error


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
        terrain = height_map_from(file)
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


def walking_parameters_from(control: Table, base: WalkingParameters) -> WalkingParameters:
    """Return the DCM walking parameters of a ``[control]`` table.

    Keys: ``dcm_gain``, ``dcm_poles``, ``preview`` (0: no preview), ``observer_gain``,
    ``observer_force_limit``, ``leaning``, ``step_adjustment``, ``max_adjustment``,
    ``prediction_step``, ``adjustment_period``; each defaults to ``base``'s value (the
    model's mass and Δz_vrp, and the kind's own defaults, e.g. a robot's reach).
    """
    preview = control.get("preview", int, base.preview or 0)
    poles = control.vector("dcm_poles", 2) if control.has("dcm_poles") else base.dcm_poles
    return replace(
        base,
        dcm_gain=control.get("dcm_gain", float, base.dcm_gain),
        dcm_poles=poles,  # type: ignore[arg-type]
        preview=None if preview == 0 else preview,
        observer_gain=control.get("observer_gain", float, base.observer_gain),
        observer_force_limit=control.get("observer_force_limit", float, base.observer_force_limit),
        leaning=control.get("leaning", bool, base.leaning),
        step_adjustment=StepAdjustment(
            control.choice(
                "step_adjustment",
                tuple(s.value for s in StepAdjustment),
                base.step_adjustment.value,
            )
        ),
        max_adjustment=control.get("max_adjustment", float, base.max_adjustment),
        prediction_step=control.get("prediction_step", float, base.prediction_step),
        adjustment_period=control.get("adjustment_period", float, base.adjustment_period),
    )


def running_parameters_from(gait: Table, control: Table, mass: float) -> RunningParameters:
    """Return the BID running parameters of a gait table and a control table.

    Gait keys: ``stance_time``, ``touchdown_height``, ``apex_height``,
    ``min_apex_clearance`` and a ``design`` sub-table for (6.47)–(6.52); control keys:
    ``preview``, ``cross_over_margin`` and ``max_touchdown_leg`` (0: none),
    ``leg_length_iterations``. The two may be one table.
    """
    default = RunningParameters(mass=mass)
    design = None
    if gait.has("design"):
        table = gait.table("design")
        design = table.numbers_into(GaitDesign())
        table.finish()
    margin = control.get("cross_over_margin", float, default.cross_over_margin or 0.0)
    leg = control.get("max_touchdown_leg", float, default.max_touchdown_leg or 0.0)
    return RunningParameters(
        mass=mass,
        stance_time=gait.get("stance_time", float, default.stance_time),
        touchdown_height=gait.get("touchdown_height", float, default.touchdown_height),
        apex_height=gait.get("apex_height", float, default.apex_height),
        min_apex_clearance=gait.get("min_apex_clearance", float, default.min_apex_clearance),
        # Scenario files preview four stances unless they say otherwise (the dataclass: 3).
        preview=control.get("preview", int, 4),
        cross_over_margin=None if margin <= 0.0 else margin,
        max_touchdown_leg=None if leg <= 0.0 else leg,
        leg_length_iterations=control.get(
            "leg_length_iterations", int, default.leg_length_iterations
        ),
        gait_design=design,
    )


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


@contextmanager
def scenario_errors(source: str | Path) -> Iterator[None]:
    """Report bad values found while building a scenario as a ScenarioError naming it."""
    try:
        yield
    except ScenarioError:
        raise
    except FootfallError as error:
        raise ScenarioError(f"scenario {source}: {error}") from error


def stance_edges(
    in_stance: npt.ArrayLike,
) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """Return the ticks at which stances begin and end in a log's stance flags.

    ``in_stance`` holds one flag per tick (> 0.5: in stance; NaN: neither); a stance begins
    at the first tick in stance after one that is not, and ends at the first tick out of
    it. A stance at the first tick has no beginning here, one at the last no end.
    """
    stance = np.asarray(in_stance) > 0.5
    starts = np.flatnonzero(stance[1:] & ~stance[:-1]) + 1
    ends = np.flatnonzero(~stance[1:] & stance[:-1]) + 1
    return starts, ends
