"""A MuJoCo world for a robot description: the same URDF as the controller's model.

The robot is compiled from the dynamics-only URDF (no meshes) with options that keep every
link a body with its URDF inertia: ``fusestatic="false"`` (fixed-joint links stay bodies),
``inertiafromgeom="false"`` and ``balanceinertia="false"``, and a free joint on the root
link. Why: a URDF root link has no joint, so MuJoCo treats it as static and, with the
default ``fusestatic``, merges it into the world body, whose mass is not counted; that is
the 76.7 kg against 90.3 kg reported for Talos (90.27 − 13.54 kg of ``base_link``).

Added: the terrain (floor plane, stair treads), a thin box under each sole (the contact
rectangle), a site at each sole, massless capsules along the links for display
(``discardvisual="false"``: MuJoCo's URDF import drops non-colliding geoms by default), a
torque motor per joint with ``ctrlrange`` = the URDF effort limit. The URDF's joint damping
and friction loss are zeroed so that the simulated robot is the rigid-body model the
controller uses. Time step 1 ms.
"""

from __future__ import annotations

import re

import mujoco
import numpy as np

from footfall.errors import InvalidInputError, RobotModelError
from footfall.footsteps import FlatTerrain, StairsTerrain, Terrain
from footfall.robot.description import RobotDescription
from footfall.robot.model import sole_frame_name
from footfall.robot.urdf import dynamics_urdf

TIMESTEP = 1e-3
"""Simulation step [s]."""

SOLE_THICKNESS = 0.01
"""Height of the sole boxes [m]; their bottom face is the sole plane."""

_COMPILER = (
    '<mujoco><compiler fusestatic="false" inertiafromgeom="false" balanceinertia="false" '
    'discardvisual="false" angle="radian"/></mujoco>'
)


STAIR_WIDTH = 4.0
"""Width of the stair treads across the walking direction [m]."""

GROUND_FRICTION = [1.0, 0.005, 0.0001]
"""MuJoCo's sliding, torsional and rolling friction of floor, treads and soles."""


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
    spec.worldbody.add_light(
        pos=[0.0, 0.0, 5.0], dir=[0.0, 0.0, -1.0], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    )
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


LINK_RADIUS = 0.025
"""Radius of the capsules drawn along the links [m] (display only)."""


def add_stick_figure(spec: mujoco.MjSpec) -> None:
    """Draw each link as capsules from its origin to its children's (display only).

    The dynamics URDF has no meshes; these geoms neither collide nor weigh anything
    (contype = conaffinity = 0, and masses come from the URDF inertias).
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
                rgba=[0.55, 0.6, 0.7, 1.0],
            )


def build_mujoco_model(
    description: RobotDescription,
    terrain: Terrain | None = None,
    timestep: float = TIMESTEP,
) -> mujoco.MjModel:
    """Return the compiled MuJoCo model of the robot on the terrain (default: z = 0 floor).

    Raises
    ------
    RobotModelError
        The URDF lacks a foot's parent body.
    InvalidInputError
        A terrain MuJoCo cannot show (see :func:`add_terrain`).
    """
    urdf = re.sub(r"(<robot[^>]*>)", r"\1" + _COMPILER, dynamics_urdf(description).text, count=1)
    spec = mujoco.MjSpec.from_string(urdf)
    spec.option.timestep = timestep
    spec.worldbody.first_body().add_freejoint(name="root")
    add_terrain(spec, terrain or FlatTerrain())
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
    for joint in spec.joints:
        if joint.type == mujoco.mjtJoint.mjJNT_FREE:
            continue
        joint.damping = np.zeros(3)  # MuJoCo 4: damping polynomial coefficients
        joint.frictionloss = 0.0
        limit = float(joint.actfrcrange[1]) if joint.actfrclimited else 0.0
        actuator = spec.add_actuator(name=joint.name, target=joint.name)
        actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
        actuator.gainprm[0] = 1.0
        if limit > 0.0:
            actuator.ctrllimited = True
            actuator.ctrlrange = [-limit, limit]
    return spec.compile()
