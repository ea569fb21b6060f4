"""URDF link inertias as MuJoCo checks them, and their minimal repair.

MuJoCo refuses to compile a model whose inertias describe no rigid body; Pinocchio takes
them as they are. Checked here, for every link of a URDF, the rules MuJoCo's compiler
applies to the bodies it makes of them (``user_objects.cc`` and ``user_model.cc``; each
link is a body, as :mod:`footfall.sim.mujoco_world` compiles them):

- a non-zero inertia tensor needs principal moments of at least mjEPS = 1e-14 kg m²
  ("inertia must have positive eigenvalues"; MuJoCo reads an all-zero tensor as none);
- the principal moments A ≤ B ≤ C must satisfy A + B ≥ C ("inertia must satisfy
  A + B >= C"), which every rigid body does;
- a moving link (one with a joint other than ``fixed``, the root included: it gets the
  free joint) needs a mass and principal moments of at least mjMINVAL = 1e-15, or a link
  fixed to it (directly or through other fixed links) that has them ("mass and inertia of
  moving bodies must be larger than mjMINVAL").

:func:`repair_inertias` changes only what breaks a rule, each by the least that mends it,
and keeps every link's inertial frame, centre of mass and principal axes: moments below
mjEPS are raised to :data:`MIN_MOMENT`; moments that break the triangle inequality are
moved along (1, 1, −1) (the two smaller up, the largest down, all by the same amount)
onto it, the smallest change of the three that mends it; a moving link without mass gets
:data:`MIN_MASS` (and :data:`MIN_MOMENT`). The repaired URDF text feeds both the
controller's Pinocchio model and the MuJoCo world, so the two still agree.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from footfall._typing import FloatArray

MJ_EPS = 1e-14
"""MuJoCo's mjEPS: the smallest principal moment of a non-zero inertia tensor [kg m²]."""

MJ_MINVAL = 1e-15
"""MuJoCo's mjMINVAL: the smallest mass [kg] and moments [kg m²] of a moving body."""

MIN_MASS = 1e-3
"""Mass a repair gives a moving link that has none [kg]: a gram, far above mjMINVAL."""

MIN_MOMENT = 1e-6
"""Principal moment a repair gives in place of one below mjEPS [kg m²]: that of a gram at
3 cm, small beside a humanoid link's (1e-4 to 1 kg m²) yet far from singular."""

TRIANGLE_SLACK = 1e-6
"""A repaired A + B − C, as a share of A + B + C: keeps rounding from breaking it again."""

_AXES = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")


@dataclass(frozen=True)
class InertiaRepair:
    """What a repair changed in one link.

    Attributes
    ----------
    link
        The URDF link.
    problem
        Which rule it broke, in words.
    mass_before, mass_after
        [kg].
    moments_before, moments_after
        Principal moments along the link's principal axes (the same before and after),
        ascending before [kg m²].
    """

    link: str
    problem: str
    mass_before: float
    mass_after: float
    moments_before: tuple[float, float, float]
    moments_after: tuple[float, float, float]

    def __str__(self) -> str:
        text = f"{self.link}: {self.problem}; "
        if self.mass_after != self.mass_before:
            text += f"mass {self.mass_before:.4g} → {self.mass_after:.4g} kg, "
        before = ", ".join(f"{m:.4g}" for m in self.moments_before)
        after = ", ".join(f"{m:.4g}" for m in self.moments_after)
        return text + f"principal moments ({before}) → ({after}) kg m²"


@dataclass
class _LinkInertia:
    """A link's inertial as read: mass [kg], principal axes (columns), moments [kg m²]."""

    link: ET.Element
    mass: float
    axes: FloatArray
    moments: FloatArray
    zero_tensor: bool

    @property
    def name(self) -> str:
        return str(self.link.get("name"))

    def has_mass(self) -> bool:
        """Whether MuJoCo counts the link as carrying mass and inertia."""
        return self.mass >= MJ_MINVAL and bool(np.all(self.moments >= MJ_MINVAL))


def _read(link: ET.Element) -> _LinkInertia:
    inertial = link.find("inertial")
    mass_element = None if inertial is None else inertial.find("mass")
    tensor_element = None if inertial is None else inertial.find("inertia")
    mass = 0.0 if mass_element is None else float(mass_element.get("value", 0.0))
    values = {
        axis: 0.0 if tensor_element is None else float(tensor_element.get(axis, 0.0))
        for axis in _AXES
    }
    tensor = np.array(
        [
            [values["ixx"], values["ixy"], values["ixz"]],
            [values["ixy"], values["iyy"], values["iyz"]],
            [values["ixz"], values["iyz"], values["izz"]],
        ]
    )
    moments, axes = np.linalg.eigh(tensor)
    return _LinkInertia(link, mass, axes, moments, not np.any(tensor))


def _tensor_problem(inertia: _LinkInertia) -> str | None:
    """Return the rule the link's tensor breaks, or None."""
    a, b, c = inertia.moments
    if inertia.zero_tensor:
        return None
    if a < MJ_EPS:
        return f"principal moment {a:.3g} kg m² is not positive (MuJoCo needs ≥ mjEPS = 1e-14)"
    if a + b < c:
        return f"principal moments break A + B ≥ C ({a:.4g} + {b:.4g} < {c:.4g} kg m²)"
    return None


def _fixed_children(root: ET.Element) -> tuple[dict[str, list[str]], set[str]]:
    """Return each link's children through fixed joints, and the moving links."""
    children: dict[str, list[str]] = {}
    moving = {str(link.get("name")) for link in root.findall("link")}
    for joint in root.findall("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            continue
        if joint.get("type") == "fixed":
            children.setdefault(str(parent.get("link")), []).append(str(child.get("link")))
            moving.discard(str(child.get("link")))
    return children, moving  # the root stays moving: it gets the free joint


def _unsupported(root: ET.Element, inertias: dict[str, _LinkInertia]) -> Iterator[str]:
    """Yield the moving links with no mass on them or on a link fixed to them."""
    children, moving = _fixed_children(root)

    def supported(name: str) -> bool:
        return inertias[name].has_mass() or any(
            supported(child) for child in children.get(name, []) if child in inertias
        )

    yield from (name for name in inertias if name in moving and not supported(name))


def _repaired_moments(moments: FloatArray) -> FloatArray:
    """Return the moments with those below mjEPS raised and A + B ≥ C restored."""
    result = np.where(moments < MJ_EPS, MIN_MOMENT, moments)
    largest = int(np.argmax(result))
    excess = 2.0 * result[largest] - result.sum()
    if excess > 0.0:
        direction = np.ones(3)
        direction[largest] = -1.0
        result = result + (excess + TRIANGLE_SLACK * result.sum()) / 3.0 * direction
    return result


def inertia_problems(root: ET.Element) -> list[str]:
    """Return, one line per link, why MuJoCo would refuse the URDF's inertias (none: [])."""
    inertias = {str(link.get("name")): _read(link) for link in root.findall("link")}
    problems = [
        f"{name}: {problem}"
        for name, inertia in inertias.items()
        if (problem := _tensor_problem(inertia)) is not None
    ]
    problems += [
        f"{name}: a moving link with mass {inertias[name].mass:.3g} kg and no link with mass"
        " fixed to it (MuJoCo needs ≥ mjMINVAL = 1e-15)"
        for name in _unsupported(root, inertias)
    ]
    return problems


def _write(inertia: _LinkInertia, mass: float, moments: FloatArray) -> None:
    """Write mass and tensor into the link's ``<inertial>``, keeping its frame."""
    inertial = inertia.link.find("inertial")
    if inertial is None:
        inertial = ET.SubElement(inertia.link, "inertial")
    for tag in ("mass", "inertia"):
        if inertial.find(tag) is None:
            ET.SubElement(inertial, tag)
    tensor = inertia.axes @ np.diag(moments) @ inertia.axes.T
    entries = {
        "ixx": tensor[0, 0],
        "iyy": tensor[1, 1],
        "izz": tensor[2, 2],
        "ixy": tensor[0, 1],
        "ixz": tensor[0, 2],
        "iyz": tensor[1, 2],
    }
    inertial.find("mass").set("value", repr(float(mass)))  # type: ignore[union-attr]
    for axis, value in entries.items():
        inertial.find("inertia").set(axis, repr(float(value)))  # type: ignore[union-attr]


def repair_inertias(root: ET.Element) -> list[InertiaRepair]:
    """Repair, in place, the URDF's inertias MuJoCo would refuse; return what changed.

    See the module's docstring for the rules and the repair.
    """
    inertias = {str(link.get("name")): _read(link) for link in root.findall("link")}
    problems = {
        name: problem
        for name, inertia in inertias.items()
        if (problem := _tensor_problem(inertia)) is not None
    }
    for name in problems:
        inertias[name].moments = _repaired_moments(inertias[name].moments)
    massless = list(_unsupported(root, inertias))
    repairs = []
    for name in sorted(set(problems) | set(massless), key=list(inertias).index):
        inertia = _read(inertias[name].link)  # as the URDF has it
        mass, moments = inertia.mass, inertias[name].moments
        if name in massless:
            mass = max(mass, MIN_MASS)
            moments = np.maximum(moments, MIN_MOMENT)
            problems.setdefault(name, "a moving link without mass (MuJoCo needs ≥ mjMINVAL)")
        moments = _repaired_moments(moments)
        _write(inertia, mass, moments)
        repairs.append(
            InertiaRepair(
                name,
                problems[name],
                inertia.mass,
                mass,
                tuple(float(m) for m in inertia.moments),  # type: ignore[arg-type]
                tuple(float(m) for m in moments),  # type: ignore[arg-type]
            )
        )
    return repairs
