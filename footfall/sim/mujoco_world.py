"""A MuJoCo world for a robot description: the same URDF as the controller's model.

The robot is compiled from the dynamics-only URDF (no meshes) with options that keep every
link a body with its URDF inertia: ``fusestatic="false"`` (fixed-joint links stay bodies),
``inertiafromgeom="false"`` and ``balanceinertia="false"``, and a free joint on the root
link. Why: a URDF root link has no joint, so MuJoCo treats it as static and, with the
default ``fusestatic``, merges it into the world body, whose mass is not counted; that is
the 76.7 kg against 90.3 kg reported for Talos (90.27 − 13.54 kg of ``base_link``).

Added: a floor, a thin box under each sole (the contact rectangle), a site at each sole, a
torque motor per joint with ``ctrlrange`` = the URDF effort limit. The URDF's joint damping
and friction loss are zeroed so that the simulated robot is the rigid-body model the
controller uses. Time step 1 ms.
"""

from __future__ import annotations

import re

import mujoco
import numpy as np

from footfall.robot.description import RobotDescription
from footfall.robot.model import dynamics_urdf, sole_frame_name

TIMESTEP = 1e-3
"""Simulation step [s]."""

SOLE_THICKNESS = 0.01
"""Height of the sole boxes [m]; their bottom face is the sole plane."""

_COMPILER = (
    '<mujoco><compiler fusestatic="false" inertiafromgeom="false" balanceinertia="false" '
    'discardvisual="true" angle="radian"/></mujoco>'
)


def build_mujoco_model(description: RobotDescription, timestep: float = TIMESTEP) -> mujoco.MjModel:
    """Return the compiled MuJoCo model of the robot on a flat floor at z = 0."""
    urdf = re.sub(r"(<robot[^>]*>)", r"\1" + _COMPILER, dynamics_urdf(description), count=1)
    spec = mujoco.MjSpec.from_string(urdf)
    spec.option.timestep = timestep
    spec.worldbody.first_body().add_freejoint(name="root")
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.0, 0.0, 0.05],
        friction=[1.0, 0.005, 0.0001],
    )
    bodies = {body.name: body for body in spec.bodies}
    sole = description.sole
    for side, foot in (("left", description.left_foot), ("right", description.right_foot)):
        if foot.parent_frame not in bodies:
            raise ValueError(f"no MuJoCo body {foot.parent_frame!r} for the {side} foot")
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
            friction=[1.0, 0.005, 0.0001],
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
