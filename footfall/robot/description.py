"""Robot descriptions as data: which URDF, which feet, which posture, which defaults.

A :class:`RobotDescription` is the typed form; a description file is its TOML form, read
by :func:`load_description`. The built-in robots are such files, shipped in
``footfall/robot/data/`` (one per robot, its file name is its name); :data:`ROBOTS` holds
them by name and :func:`get_robot` takes a built-in name or a file's path, so a new robot
needs no edit to footfall. A description file holds, every key but the marked optional
ones required::

    name = "romeo"                  # optional: the file's stem
    urdf = "romeo_description/urdf/romeo_small.urdf"
    srdf = "romeo_description/srdf/romeo_small.srdf"   # optional
    posture_name = "half_sitting"   # optional: a configuration of the SRDF
    torso_frame = "torso"
    repair_inertias = true          # optional, default false (see footfall.robot.inertia)

    [left_foot]                     # and [right_foot]
    parent_frame = "l_sole"         # a URDF frame the sole is fixed to
    sole_offset = [0.0, 0.0, 0.0]   # optional: the sole centre in it [m]

    [sole]                          # the contact rectangle in the sole frame [m]
    front = 0.12
    back = 0.07
    half_width = 0.06

    [posture]                       # optional: joint angles [rad] over the SRDF's
    LKneePitch = 0.5

    [armature]                      # optional: the motors' reflected rotor inertia [kg m²]
    LKneePitch = 0.02               # per joint; joints not named have none

    [controller]                    # optional: the controller defaults
    upper_body_posture_weight = 1e-2
    sole_margin = 0.0               # [m]
    max_step_adjustment = 0.2       # [m]

    [wbc]                           # optional: any number field of footfall.wbc.WbcGains
    swing_weight = 5e3              # the robot's own, below a scenario's [wbc]

A relative ``urdf`` or ``srdf`` path is looked up beside the description file first, then
in example-robot-data's ``robots`` folder (installed as data: no network at run time).
Unknown keys are refused by name, with the nearest known key.
"""

from __future__ import annotations

import difflib
import math
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from footfall.errors import (
    InvalidInputError,
    RobotDescriptionError,
    RobotModelError,
    UnknownRobotError,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


@dataclass(frozen=True)
class SoleRectangle:
    """The contact rectangle of a sole in the sole frame (x forward, y left) [m]."""

    front: float
    back: float
    half_width: float

    def corners(self, margin: float = 0.0) -> tuple[tuple[float, float, float], ...]:
        """Return the four corners (x, y, 0) [m]: front left, front right, back right, back left.

        ``margin`` [m] moves every edge inwards by that much.

        Raises
        ------
        InvalidInputError
            The margin is negative or leaves no rectangle.
        """
        if not 0.0 <= margin < min(self.front, self.back, self.half_width):
            raise InvalidInputError(
                f"a sole margin must lie in [0, {min(self.front, self.back, self.half_width)}) m,"
                f" got {margin}"
            )
        front, back, half_width = self.front - margin, self.back - margin, self.half_width - margin
        return (
            (front, half_width, 0.0),
            (front, -half_width, 0.0),
            (-back, -half_width, 0.0),
            (-back, half_width, 0.0),
        )


@dataclass(frozen=True)
class FootDescription:
    """Where a foot's sole is.

    Attributes
    ----------
    parent_frame
        A frame of the URDF the sole is fixed to.
    sole_offset
        Position of the sole centre in ``parent_frame`` [m]; the sole frame has the
        parent's orientation.
    """

    parent_frame: str
    sole_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class RobotDescription:
    """Everything footfall needs to know about one humanoid.

    Attributes
    ----------
    name
        Registry name.
    urdf
        The URDF: an absolute path, or one below example-robot-data's ``robots`` folder.
    left_foot, right_foot
        The soles.
    sole
        The sole rectangle, shared by both feet.
    torso_frame
        The frame whose orientation the torso task controls.
    srdf, posture_name
        SRDF (a path as ``urdf``) and the name of its reference configuration, if any.
    posture
        Joint angles [rad] of the reference posture (bent knees), overriding the SRDF;
        joints not named stay at zero (or at the SRDF value).
    armature
        Reflected rotor inertia [kg m²] per joint name (a motor's rotor inertia times its
        gear ratio squared, added to the joint's diagonal of the mass matrix), in the
        controller's model and the simulated robot alike; joints not named have none. On
        a light distal link it dominates: G1's ankle roll link alone has about 0.4 g m²
        about its axis, its two ankle motors 7.2 g m².
    upper_body_posture_weight
        Whole-body posture weight of the joints off the legs [1/(rad/s²)²], the default of
        ``WbcGains.upper_body_posture_weight``: how firmly arms, waist and head keep their
        posture while the legs walk.
    sole_margin
        How far inside the sole's edges the whole-body controller keeps the contact forces'
        corners [m], the default of ``WbcGains.sole_margin``.
    max_step_adjustment
        The largest step adjustment the robot's reach allows [m]: how far a step may land
        from its planned foothold.
    repair_inertias
        Whether to repair the URDF's link inertias MuJoCo would refuse (see
        :mod:`footfall.robot.inertia`) rather than raise :class:`~footfall.errors.InertiaError`.
    wbc_gains
        Number fields of :class:`~footfall.wbc.WbcGains` this robot's whole-body controller
        starts from (a description file's ``[wbc]`` table), below a scenario's ``[wbc]``;
        their names are checked where the gains are formed
        (:meth:`~footfall.wbc.WbcGains.for_robot`).
    """

    name: str
    urdf: str
    left_foot: FootDescription
    right_foot: FootDescription
    sole: SoleRectangle
    torso_frame: str
    srdf: str | None = None
    posture_name: str | None = None
    posture: dict[str, float] = field(default_factory=dict)
    armature: dict[str, float] = field(default_factory=dict)
    upper_body_posture_weight: float = 1e-2
    sole_margin: float = 0.0
    max_step_adjustment: float = 0.2
    repair_inertias: bool = False
    wbc_gains: dict[str, float] = field(default_factory=dict)


def robots_directory() -> Path:
    """Return example-robot-data's ``robots`` folder.

    Raises
    ------
    RobotModelError
        The package is not installed.
    """
    for base in (Path(p) for p in sys.path if p):
        candidate = base / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if candidate.is_dir():
            return candidate
    raise RobotModelError(
        "example-robot-data is not installed (pip install example-robot-data): its robots "
        "folder was not found below any sys.path entry"
    )


def robot_file(path: str) -> Path:
    """Return the file a description's ``urdf`` or ``srdf`` names (see :class:`RobotDescription`).

    Raises
    ------
    RobotModelError
        No such file.
    """
    resolved = Path(path) if Path(path).is_absolute() else robots_directory() / path
    if not resolved.is_file():
        raise RobotModelError(
            f"no file {resolved} (a relative path in a description file is looked up beside "
            "it, then in example-robot-data's robots folder)"
        )
    return resolved


# A description file, key by key: a reader per value (value, dotted key → typed value).
_Reader = Callable[[Any, str], Any]


def _refuse(key: str, expected: str, value: Any) -> RobotDescriptionError:
    return RobotDescriptionError(f"'{key}' must be {expected}, got {value!r}")


def _text(value: Any, key: str) -> str:
    if not isinstance(value, str):
        raise _refuse(key, "a string", value)
    return value


def _flag(value: Any, key: str) -> bool:
    if not isinstance(value, bool):
        raise _refuse(key, "true or false", value)
    return value


def _number(value: Any, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _refuse(key, "a number", value)
    return float(value)


def _point(value: Any, key: str) -> tuple[float, float, float]:
    if not isinstance(value, list) or len(value) != 3:
        raise _refuse(key, "a list of 3 numbers", value)
    x, y, z = (_number(v, key) for v in value)
    return (x, y, z)


def _fields(
    table: Any, path: str, readers: Mapping[str, _Reader], required: tuple[str, ...] = ()
) -> dict[str, Any]:
    """Return the table's values read by ``readers``; unknown and missing keys refused."""
    if not isinstance(table, Mapping):
        raise _refuse(path, "a table", table)
    for key in table:
        if key not in readers:
            near = difflib.get_close_matches(key, list(readers), n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else f"; known: {', '.join(readers)}"
            raise RobotDescriptionError(f"unknown key '{path}{key}'{hint}")
    missing = [key for key in required if key not in table]
    if missing:
        raise RobotDescriptionError(f"missing key '{path}{missing[0]}'")
    return {key: readers[key](value, f"{path}{key}") for key, value in table.items()}


def _foot(value: Any, key: str) -> FootDescription:
    readers = {"parent_frame": _text, "sole_offset": _point}
    return FootDescription(**_fields(value, f"{key}.", readers, ("parent_frame",)))


def _sole(value: Any, key: str) -> SoleRectangle:
    edges = ("front", "back", "half_width")
    return SoleRectangle(**_fields(value, f"{key}.", dict.fromkeys(edges, _number), edges))


def _named_values(value: Any, key: str, reader: _Reader) -> dict[str, Any]:
    """Return a table of any names (checked where they are used), each value read by ``reader``."""
    names = value if isinstance(value, Mapping) else ()
    return _fields(value, f"{key}.", dict.fromkeys(names, reader))


def _inertia(value: Any, key: str) -> float:
    inertia = _number(value, key)
    if not (math.isfinite(inertia) and inertia >= 0.0):
        raise _refuse(key, "a finite inertia >= 0 kg m²", value)
    return inertia


def _posture(value: Any, key: str) -> dict[str, float]:
    return _named_values(value, key, _number)  # joint names: the model checks them


def _armature(value: Any, key: str) -> dict[str, float]:
    return _named_values(value, key, _inertia)  # joint names: the model checks them


def _gains(value: Any, key: str) -> dict[str, float]:
    return _named_values(value, key, _number)  # WbcGains checks the names


def _controller(value: Any, key: str) -> dict[str, float]:
    defaults = ("upper_body_posture_weight", "sole_margin", "max_step_adjustment")
    return _fields(value, f"{key}.", dict.fromkeys(defaults, _number))


_TOP: dict[str, _Reader] = {
    "name": _text,
    "urdf": _text,
    "srdf": _text,
    "posture_name": _text,
    "torso_frame": _text,
    "repair_inertias": _flag,
    "left_foot": _foot,
    "right_foot": _foot,
    "sole": _sole,
    "posture": _posture,
    "armature": _armature,
    "controller": _controller,
    "wbc": _gains,
}
_REQUIRED = ("urdf", "left_foot", "right_foot", "sole", "torso_frame")


def description_from_table(
    table: Mapping[str, Any], name: str, folder: Path | None = None
) -> RobotDescription:
    """Return the description a parsed description file holds.

    ``name`` is the robot's name unless the table gives one; relative ``urdf`` and ``srdf``
    paths that name a file in ``folder`` become absolute paths to it.

    Raises
    ------
    RobotDescriptionError
        An unknown, missing or ill-typed key (named in the message), or a sole margin
        that leaves no sole.
    """
    values = _fields(table, "", _TOP, _REQUIRED)
    values.update(values.pop("controller", {}))
    if "wbc" in values:
        values["wbc_gains"] = values.pop("wbc")
    values.setdefault("name", name)
    for key in ("urdf", "srdf"):
        if key in values and folder is not None and (folder / values[key]).is_file():
            values[key] = str((folder / values[key]).resolve())
    description = RobotDescription(**values)
    try:
        description.sole.corners(description.sole_margin)
    except InvalidInputError as error:
        raise RobotDescriptionError(f"'controller.sole_margin' of {name}: {error}") from error
    return description


def load_description(path: str | Path) -> RobotDescription:
    """Read a robot description file (TOML, see this module's docstring).

    Raises
    ------
    RobotDescriptionError
        The file is missing or not TOML, or a key is unknown, missing or ill-typed (the
        message names it and the file).
    """
    path = Path(path)
    try:
        table = tomllib.loads(path.read_text())
    except OSError as error:
        raise RobotDescriptionError(f"cannot read the robot description {path}: {error}") from error
    except tomllib.TOMLDecodeError as error:
        raise RobotDescriptionError(f"{path} is not valid TOML: {error}") from error
    try:
        return description_from_table(table, path.stem, path.parent)
    except RobotDescriptionError as error:
        raise RobotDescriptionError(f"{path}: {error}") from None


def _builtin_robots() -> dict[str, RobotDescription]:
    folder = resources.files("footfall.robot") / "data"
    robots = {}
    for entry in sorted(folder.iterdir(), key=lambda entry: entry.name):
        if entry.name.endswith(".toml"):
            with resources.as_file(entry) as path:
                description = load_description(path)
            robots[description.name] = description
    return robots


ROBOTS = _builtin_robots()
"""The robot descriptions shipped with footfall (``footfall/robot/data/*.toml``), by name."""

TALOS = ROBOTS["talos"]
"""PAL Robotics' Talos."""

G1 = ROBOTS["g1"]
"""Unitree's G1 (29 joints)."""


def get_robot(name_or_path: str | Path) -> RobotDescription:
    """Return the built-in robot of that name, or the description in that file.

    A name that is not a built-in robot is read as a path when it ends in ``.toml`` or
    names an existing file.

    Raises
    ------
    UnknownRobotError
        Neither a built-in robot nor a file; the message lists the built-in ones.
    RobotDescriptionError
        The file is not a valid description.
    """
    if isinstance(name_or_path, str) and name_or_path in ROBOTS:
        return ROBOTS[name_or_path]
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.is_file():
        return load_description(path)
    raise UnknownRobotError(
        f"unknown robot {str(name_or_path)!r}; footfall knows {', '.join(sorted(ROBOTS))}"
        " (or give a description file's path)"
    )
