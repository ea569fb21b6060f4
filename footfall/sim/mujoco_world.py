"""A MuJoCo world for a robot description: the same URDF as the controller's model.

The robot is compiled from the dynamics-only URDF (no meshes) with options that keep every
link a body with its URDF inertia: ``fusestatic="false"`` (fixed-joint links stay bodies),
``inertiafromgeom="false"`` and ``balanceinertia="false"``, and a free joint on the root
link. Why: a URDF root link has no joint, so MuJoCo treats it as static and, with the
default ``fusestatic``, merges it into the world body, whose mass is not counted; that is
the 76.7 kg against 90.3 kg reported for Talos (90.27 − 13.54 kg of ``base_link``).

Added: the terrain (floor plane, stair treads), a thin box under each sole (the contact
rectangle, the robot's only collision geometry), a site at each sole, a torque motor per
joint with ``ctrlrange`` = the URDF effort limit. The URDF's joint damping and friction
loss are zeroed so that the simulated robot is the rigid-body model the controller uses;
a scenario's ``[world]`` table makes it differ on purpose (:mod:`footfall.sim.world`).
Time step 1 ms.

Friction is Coulomb's, hard: elliptic friction cones with ``impratio`` =
:data:`FRICTION_IMPRATIO`, as MuJoCo Menagerie's legged robots have it. MuJoCo's default
(pyramidal cones, ``impratio`` 1) gives its friction the normal force's softness, and a
sole creeps under any tangential load, even one far inside the friction cone (the README
gives the slip measured on ``walk`` with either).

For display only (no contact, no mass: ``contype = conaffinity = 0`` and the inertias are
the URDF's): the URDF's visual elements (:func:`add_visuals`; STL/OBJ meshes, boxes,
cylinders, spheres) in geom group :data:`VISUAL_GROUP`, or capsules along the links for a
URDF without any; a sky, haze at the horizon, and a light that follows the robot so that
its shadow stays with it.
"""

from __future__ import annotations

import logging
import re
import xml.etree.ElementTree as ET
from contextlib import suppress
from pathlib import Path

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from footfall.errors import InvalidInputError, RobotModelError
from footfall.footsteps import FlatTerrain, StairsTerrain, Terrain
from footfall.robot.description import RobotDescription, robot_file, robots_directory
from footfall.robot.model import sole_frame_name
from footfall.robot.urdf import dynamics_urdf
from footfall.sim.world import NOMINAL, WorldDifference, apply_world_difference, set_joint_damping

logger = logging.getLogger(__name__)

TIMESTEP = 1e-3
"""Simulation step [s]."""

SOLE_THICKNESS = 0.01
"""Height of the sole boxes [m]; their bottom face is the sole plane."""

_COMPILER = (
    '<mujoco><compiler fusestatic="false" inertiafromgeom="false" balanceinertia="false" '
    'discardvisual="false" strippath="false" angle="radian"/></mujoco>'
)


STAIR_WIDTH = 4.0
"""Width of the stair treads across the walking direction [m]."""

GROUND_FRICTION = [1.0, 0.005, 0.0001]
"""MuJoCo's sliding, torsional and rolling friction of floor, treads and soles."""

FRICTION_IMPRATIO = 100.0
"""MuJoCo's ratio of frictional to normal constraint impedance (with elliptic cones)."""

VISUAL_GROUP = 2
"""Geom group of the display-only geoms (MuJoCo's viewer and renderer show groups 0–2)."""

MESH_FORMATS = frozenset({".stl", ".obj", ".msh"})
"""Mesh file types MuJoCo reads; URDF visuals in others (COLLADA .dae) are left out."""

LIGHT_HEIGHT = 4.0
"""Height of the light above the robot's CoM [m], which it follows."""


def add_terrain(spec: mujoco.MjSpec, terrain: Terrain) -> None:
    """Add the terrain's geoms to the world: a floor plane, and a box per raised tread.

    Flat terrain is a plane at its elevation; stairs are a plane at their lowest level
    with one box per higher tread (the first and last reaching 50 m out).

    Raises
    ------
    InvalidInputError
        A terrain MuJoCo cannot show yet (crater, height map, stones).
    """
    if isinstance(terrain, FlatTerrain):
        floor, treads = terrain.elevation, []
    elif isinstance(terrain, StairsTerrain):
        edges = [-50.0, *terrain.edges, 50.0]
        floor = min(terrain.levels)
        treads = [
            (edges[i], edges[i + 1], level)
            for i, level in enumerate(terrain.levels)
            if level > floor
        ]
    else:
        raise InvalidInputError(
            f"MuJoCo worlds support flat and stairs terrain, not {type(terrain).__name__}"
        )
    grid = spec.add_texture(
        name="grid",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.25, 0.3, 0.35],
        rgb2=[0.35, 0.4, 0.45],
        width=300,
        height=300,
    )
    material = spec.add_material(name="grid", texrepeat=[2.0, 2.0], texuniform=True)
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = grid.name
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.0, 0.0, 0.05],
        pos=[0.0, 0.0, floor],
        friction=GROUND_FRICTION,
        material="grid",
    )
    for k, (start, end, level) in enumerate(treads):
        half_height = 0.5 * (level - floor)
        spec.worldbody.add_geom(
            name=f"tread_{k}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * (end - start), 0.5 * STAIR_WIDTH, half_height],
            pos=[0.5 * (start + end), 0.0, floor + half_height],
            friction=GROUND_FRICTION,
        )


def add_scenery(spec: mujoco.MjSpec, robot_root: mujoco.MjsBody) -> None:
    """Add a sky, haze at the horizon and a light that follows ``robot_root``'s subtree CoM.

    A directional light's shadow map covers a box around the light's axis; a light fixed
    in the world loses the robot's shadow once it has walked out of that box (about 2 m
    for Talos), one whose axis tracks the robot's CoM keeps it.
    """
    spec.add_texture(
        name="sky",
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.55, 0.7, 0.85],
        rgb2=[0.95, 0.97, 1.0],
        width=512,
        height=3072,
    )
    spec.visual.rgba.haze = [0.95, 0.97, 1.0, 1.0]
    spec.visual.quality.shadowsize = 1024  # enough for the tight box below; renders fast
    spec.visual.map.shadowclip = 0.3  # a box ±0.3 × extent (Talos: ±0.6 m): little acne
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.4, 0.4, 0.4]
    robot_root.add_light(
        name="sun",
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM,
        pos=[-0.3 * LIGHT_HEIGHT, -0.2 * LIGHT_HEIGHT, LIGHT_HEIGHT],  # its axis: through the CoM
        dir=[0.3, 0.2, -1.0],
        diffuse=[0.6, 0.6, 0.6],
        castshadow=True,
    )


def _mesh_file(filename: str, urdf: Path) -> Path | None:
    """Return the file a URDF mesh ``filename`` names, or None where none is found.

    ``package://NAME/rest`` is looked up in an ancestor folder of the URDF named NAME and
    in the installed share folder (example-robot-data's meshes are
    ``package://example-robot-data/robots/...``); ``file://`` paths are taken as they are,
    relative ones beside the URDF.
    """
    if filename.startswith("file://"):
        candidates = [Path(filename[len("file://") :])]
    elif filename.startswith("package://"):
        package, _, rest = filename[len("package://") :].partition("/")
        candidates = [parent / rest for parent in urdf.parents if parent.name == package]
        with suppress(RobotModelError):  # without example-robot-data: the URDF's folders
            candidates.append(robots_directory().parents[1] / package / rest)
    else:
        candidates = [urdf.parent / filename]
    return next((path for path in candidates if path.is_file()), None)


GREY = (0.7, 0.7, 0.7, 1.0)
"""Colour of a visual without a material [RGBA]."""


def _numbers(text: str | None, default: str) -> list[float]:
    return [float(x) for x in (text or default).split()]


def _urdf_colours(root: ET.Element) -> dict[str, list[float]]:
    """Return the URDF's named material colours (RGBA in [0, 1])."""
    colours = {}
    for material in root.iter("material"):
        colour = material.find("color")
        if material.get("name") and colour is not None and colour.get("rgba"):
            colours[str(material.get("name"))] = _numbers(colour.get("rgba"), "")
    return colours


def _shape(
    shape: ET.Element, urdf: Path, spec: mujoco.MjSpec, meshes: dict[tuple[str, str], str]
) -> dict[str, object] | None:
    """Return the geom fields of a URDF ``<geometry>`` child (None: MuJoCo cannot show it).

    A mesh is added to ``spec`` once per file and scale; ``meshes`` remembers their names.
    """
    if shape.tag == "mesh":
        path = _mesh_file(shape.get("filename", ""), urdf)
        if path is None or path.suffix.lower() not in MESH_FORMATS:
            return None
        key = (str(path), shape.get("scale", "1 1 1"))
        if key not in meshes:
            meshes[key] = f"visual_mesh_{len(meshes)}"
            spec.add_mesh(name=meshes[key], file=key[0], scale=_numbers(key[1], ""))
        return {"type": mujoco.mjtGeom.mjGEOM_MESH, "meshname": meshes[key]}
    if shape.tag == "box":
        half_sizes = [0.5 * s for s in _numbers(shape.get("size"), "0 0 0")]
        return {"type": mujoco.mjtGeom.mjGEOM_BOX, "size": half_sizes}
    radius = float(shape.get("radius", "0"))
    if shape.tag == "cylinder":
        half_length = 0.5 * float(shape.get("length", "0"))
        return {"type": mujoco.mjtGeom.mjGEOM_CYLINDER, "size": [radius, half_length, 0.0]}
    if shape.tag == "sphere":
        return {"type": mujoco.mjtGeom.mjGEOM_SPHERE, "size": [radius, 0.0, 0.0]}
    return None


def add_visuals(spec: mujoco.MjSpec, description: RobotDescription) -> int:
    """Add the URDF's visual elements to their links' bodies; return how many were added.

    Each becomes a geom in group :data:`VISUAL_GROUP` that neither collides nor weighs,
    posed by the visual's ``origin`` (``rpy``: rotations about the fixed x, y, z axes) and
    coloured by its material: meshes in the formats MuJoCo reads (:data:`MESH_FORMATS`,
    scaled as the URDF says), boxes, cylinders and spheres. Visuals in other formats, or
    whose file is missing, are left out and logged (logger ``footfall.sim.mujoco_world``,
    level INFO).
    """
    urdf = robot_file(description.urdf)
    root = ET.parse(urdf).getroot()
    colours = _urdf_colours(root)
    bodies = {body.name: body for body in spec.bodies}
    meshes: dict[tuple[str, str], str] = {}
    left_out: list[str] = []
    added = 0
    for link in root.findall("link"):
        body = bodies.get(link.get("name", ""))
        if body is None:
            continue
        for visual in link.findall("visual"):
            geometry = visual.find("geometry")
            shape = None if geometry is None or len(geometry) == 0 else geometry[0]
            fields = None if shape is None else _shape(shape, urdf, spec, meshes)
            if fields is None:
                left_out.append(f"{link.get('name')}")
                continue
            origin = visual.find("origin")
            x, y, z, w = Rotation.from_euler(
                "xyz", _numbers(None if origin is None else origin.get("rpy"), "0 0 0")
            ).as_quat()
            material = visual.find("material")
            colour = None if material is None else material.find("color")
            if colour is not None and colour.get("rgba"):
                rgba = _numbers(colour.get("rgba"), "")
            else:
                name = "" if material is None else material.get("name", "")
                rgba = colours.get(name, list(GREY))
            body.add_geom(
                pos=_numbers(None if origin is None else origin.get("xyz"), "0 0 0"),
                quat=[w, x, y, z],
                rgba=rgba,
                contype=0,
                conaffinity=0,
                mass=0.0,
                group=VISUAL_GROUP,
                **fields,
            )
            added += 1
    if left_out:
        logger.info(
            "%s: visuals of %d link(s) left out (a format MuJoCo does not read, or no file): %s",
            description.name,
            len(left_out),
            ", ".join(left_out),
        )
    return added


LINK_RADIUS = 0.025
"""Radius of the capsules drawn along the links [m] (display only)."""


def add_stick_figure(spec: mujoco.MjSpec) -> None:
    """Draw each link as capsules from its origin to its children's (display only).

    For a URDF without visuals MuJoCo can show; these geoms neither collide nor weigh
    anything (contype = conaffinity = 0, and masses come from the URDF inertias).
    """
    for body in spec.bodies:
        for child in body.bodies:
            offset = np.asarray(child.pos, dtype=float)
            if np.linalg.norm(offset) < 1e-3:
                continue
            body.add_geom(
                type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                fromto=[0.0, 0.0, 0.0, *offset.tolist()],
                size=[LINK_RADIUS, 0.0, 0.0],
                contype=0,
                conaffinity=0,
                mass=0.0,
                group=VISUAL_GROUP,
                rgba=[0.55, 0.6, 0.7, 1.0],
            )


def build_mujoco_model(
    description: RobotDescription,
    terrain: Terrain | None = None,
    timestep: float = TIMESTEP,
    visuals: bool = True,
    world: WorldDifference = NOMINAL,
) -> mujoco.MjModel:
    """Return the compiled MuJoCo model of the robot on the terrain (default: z = 0 floor).

    ``visuals`` adds the URDF's visual meshes (:func:`add_visuals`); they change nothing
    in the physics, but take a second to load (without them: a stick figure). ``world``
    changes the simulated robot and its contacts away from the controller's model
    (:func:`~footfall.sim.world.apply_world_difference`; default: none).

    Raises
    ------
    RobotModelError
        The URDF lacks a foot's parent body or a joint the armature names.
    InvalidInputError
        A terrain MuJoCo cannot show (see :func:`add_terrain`), or ``world`` names a body
        the robot lacks.
    """
    urdf = re.sub(r"(<robot[^>]*>)", r"\1" + _COMPILER, dynamics_urdf(description).text, count=1)
    spec = mujoco.MjSpec.from_string(urdf)
    spec.option.timestep = timestep
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC  # hard friction: see the module docstring
    spec.option.impratio = FRICTION_IMPRATIO
    robot_root = spec.worldbody.first_body()
    robot_root.add_freejoint(name="root")
    add_terrain(spec, terrain or FlatTerrain())
    add_scenery(spec, robot_root)
    if not visuals or add_visuals(spec, description) == 0:
        add_stick_figure(spec)
    bodies = {body.name: body for body in spec.bodies}
    sole = description.sole
    for side, foot in (("left", description.left_foot), ("right", description.right_foot)):
        if foot.parent_frame not in bodies:
            raise RobotModelError(f"no MuJoCo body {foot.parent_frame!r} for the {side} foot")
        body = bodies[foot.parent_frame]
        centre = np.array(foot.sole_offset) + np.array(
            [(sole.front - sole.back) / 2, 0.0, SOLE_THICKNESS / 2]
        )
        body.add_geom(
            name=f"{side}_sole",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[(sole.front + sole.back) / 2, sole.half_width, SOLE_THICKNESS / 2],
            pos=centre.tolist(),
            mass=0.0,
            friction=GROUND_FRICTION,
        )
        body.add_site(name=sole_frame_name(description, side), pos=list(foot.sole_offset))
    unknown = set(description.armature) - {joint.name for joint in spec.joints}
    if unknown:
        raise RobotModelError(f"no MuJoCo joint {sorted(unknown)[0]!r} for the armature")
    for joint in spec.joints:
        if joint.type == mujoco.mjtJoint.mjJNT_FREE:
            continue
        set_joint_damping(joint, 0.0)
        joint.frictionloss = 0.0
        joint.armature = description.armature.get(joint.name, 0.0)  # the controller's too
        limit = float(joint.actfrcrange[1]) if joint.actfrclimited else 0.0
        # MuJoCo's URDF import also clamps the joint's total actuator force to the effort
        # limit (actfrcrange): the motor's ctrlrange below is the one limit we keep.
        joint.actfrclimited = False
        actuator = spec.add_actuator(name=joint.name, target=joint.name)
        actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
        actuator.gainprm[0] = 1.0
        if limit > 0.0 and world.motor_limits:
            actuator.ctrllimited = True
            actuator.ctrlrange = [-limit, limit]
    if world.changes_model:
        apply_world_difference(spec, description, world, VISUAL_GROUP)
    return spec.compile()
