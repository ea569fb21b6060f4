"""How the simulated world differs from the controller's model: a scenario's ``[world]`` table.

The controller's Pinocchio model is always the robot description's nominal URDF; a
:class:`WorldDifference` changes only the MuJoCo world the robot lives in
(:func:`apply_world_difference`, on the model spec before it is compiled):

- mass and inertia: every body's mass and rotational inertia times ``mass_scale`` (a body
  of the same shape, denser: its CoM stays), and per body times ``body_mass_scales``;
- a payload: a rigid body of ``mass`` [kg] welded to a robot body at ``offset`` [m] (in
  that body's frame), a solid sphere of :data:`PAYLOAD_RADIUS` for its inertia;
- contact: the sliding friction μ of the ground and the soles (MuJoCo takes the larger
  of a pair's, so both are set), and the contact softness of both, MuJoCo's ``solref``
  (time constant [s], damping ratio) and ``solimp`` (five numbers, see MuJoCo's
  "Solver parameters");
- joints: viscous damping [N m s/rad], dry friction (MuJoCo's ``frictionloss``) [N m] and
  rotor inertia (``armature``) [kg m²] on every actuated joint (damping and friction
  zero in the nominal world, the armature the robot description's, which the controller's
  model has too; the world's armature adds to it);
- motors: a pure delay [s] of the commanded torques and a first-order response of time
  constant T [s] (:class:`~footfall.sim.signals.TorqueResponse`).

The default, :data:`NOMINAL`, changes nothing: the world is the controller's model.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from footfall._checks import as_array
from footfall.errors import InvalidInputError
from footfall.robot.description import RobotDescription

PAYLOAD_BODY = "footfall_payload"
"""Name of the payload's MuJoCo body."""

PAYLOAD_RADIUS = 0.1
"""Radius [m] of the solid sphere whose inertia the payload has: I = 2/5 m r²."""


@dataclass(frozen=True)
class Payload:
    """A rigid mass welded to a robot body, unknown to the controller.

    Attributes
    ----------
    mass
        [kg], positive.
    body
        The robot body (a URDF link) it is fixed to; None: the description's torso frame.
    offset
        Its centre in that body's frame [m].
    """

    mass: float
    body: str | None = None
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass) and self.mass > 0.0):
            raise InvalidInputError(f"a payload's mass must be positive [kg], got {self.mass}")
        as_array(self.offset, "payload offset", (3,))

    def body_name(self, description: RobotDescription) -> str:
        """Return the body it is fixed to on ``description``'s robot."""
        return self.body or description.torso_frame

    @property
    def inertia(self) -> tuple[float, float, float]:
        """Return its principal moments of inertia [kg m²]: a solid sphere's, 2/5 m r²."""
        moment = 0.4 * self.mass * PAYLOAD_RADIUS**2
        return (moment, moment, moment)


@dataclass(frozen=True)
class WorldDifference:
    """How the MuJoCo world differs from the controller's model (see the module docstring).

    Attributes
    ----------
    mass_scale
        Factor on every body's mass and inertia (1: nominal).
    body_mass_scales
        (body, factor) pairs on top of ``mass_scale``.
    payload
        An unmodelled mass, or None.
    friction
        Sliding friction μ of the ground and the soles; None: the nominal world's 1.0.
    contact_solref, contact_solimp
        MuJoCo's contact softness of the ground and the soles; None: MuJoCo's defaults.
    joint_damping
        [N m s/rad] on every actuated joint.
    joint_friction
        Dry friction [N m] (MuJoCo's ``frictionloss``) on every actuated joint.
    joint_armature
        Rotor inertia [kg m²] on every actuated joint, beyond the robot's own
        (``RobotDescription.armature``, which the controller's model has too).
    torque_delay
        Pure delay [s] between a commanded torque and the motor's (whole time steps).
    torque_time_constant
        T [s] of the motors' first-order torque response; 0: immediate.
    motor_limits
        The motors saturate at the URDF's effort limits; False: motors without torque
        limits (the thesis's Toro simulations, Sec. 6.8; ``[wbc] torque_limits = false``
        lifts the controller's and these together).
    """

    mass_scale: float = 1.0
    body_mass_scales: tuple[tuple[str, float], ...] = ()
    payload: Payload | None = None
    friction: float | None = None
    contact_solref: tuple[float, float] | None = None
    contact_solimp: tuple[float, float, float, float, float] | None = None
    joint_damping: float = 0.0
    joint_friction: float = 0.0
    joint_armature: float = 0.0
    torque_delay: float = 0.0
    torque_time_constant: float = 0.0
    motor_limits: bool = True

    def __post_init__(self) -> None:
        scales = (("mass_scale", self.mass_scale), *self.body_mass_scales)
        for name, value in scales:
            if not (math.isfinite(value) and value > 0.0):
                raise InvalidInputError(f"mass scale {name!r} must be positive, got {value}")
        if self.friction is not None and not (math.isfinite(self.friction) and self.friction > 0.0):
            raise InvalidInputError(f"friction must be positive, got {self.friction}")
        for name in (
            "joint_damping",
            "joint_friction",
            "joint_armature",
            "torque_delay",
            "torque_time_constant",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise InvalidInputError(f"{name} must be >= 0, got {value}")
        if self.contact_solref is not None:
            as_array(self.contact_solref, "contact_solref", (2,))
            if min(self.contact_solref) <= 0.0:
                raise InvalidInputError(
                    "contact_solref (time constant [s], damping ratio) must be positive, "
                    f"got {self.contact_solref}"
                )
        if self.contact_solimp is not None:
            solimp = as_array(self.contact_solimp, "contact_solimp", (5,))
            if not (0.0 < solimp[0] <= solimp[1] < 1.0 and solimp[2] > 0.0):
                raise InvalidInputError(
                    "contact_solimp must be (d0, d_width, width [m], midpoint, power) with "
                    f"0 < d0 <= d_width < 1 and width > 0, got {self.contact_solimp}"
                )

    @property
    def changes_model(self) -> bool:
        """Whether the MuJoCo model differs from the nominal one (the motors aside)."""
        return (
            replace(self, torque_delay=0.0, torque_time_constant=0.0, motor_limits=True) != NOMINAL
        )

    @property
    def changes_actuation(self) -> bool:
        """Whether the motors delay or filter the commanded torques."""
        return self.torque_delay > 0.0 or self.torque_time_constant > 0.0

    def summary(self, description: RobotDescription) -> str:
        """Return what differs, in a few words (empty for the nominal world)."""
        parts = []
        if self.mass_scale != 1.0:
            parts.append(f"mass and inertia × {self.mass_scale:g}")
        parts += [f"{body} × {factor:g}" for body, factor in self.body_mass_scales]
        if self.payload is not None:
            parts.append(f"{self.payload.mass:g} kg on {self.payload.body_name(description)}")
        if self.friction is not None:
            parts.append(f"friction {self.friction:g}")
        if self.contact_solref is not None or self.contact_solimp is not None:
            parts.append("soft contacts")
        for name, value, unit in (
            ("joint damping", self.joint_damping, "N m s/rad"),
            ("joint friction", self.joint_friction, "N m"),
            ("armature", self.joint_armature, "kg m²"),
            ("torque delay", 1e3 * self.torque_delay, "ms"),
            ("torque lag", 1e3 * self.torque_time_constant, "ms"),
        ):
            if value:
                parts.append(f"{name} {value:g} {unit}")
        if not self.motor_limits:
            parts.append("motors without torque limits")
        return ", ".join(parts)


NOMINAL = WorldDifference()
"""No difference: the simulated robot is the controller's model."""


def _scale_inertia(body: mujoco.MjsBody, factor: float) -> None:
    """Multiply a body's mass and rotational inertia (diagonal or full) by ``factor``."""
    body.mass = body.mass * factor
    body.inertia = np.asarray(body.inertia) * factor
    full = np.asarray(body.fullinertia)
    if not np.isnan(full[0]):
        body.fullinertia = full * factor


def check_world_bodies(
    world: WorldDifference, description: RobotDescription, bodies: Collection[str]
) -> None:
    """Raise unless the bodies ``world`` scales or loads are among the robot's ``bodies``.

    Raises
    ------
    InvalidInputError
        A body scale or the payload names a body the robot lacks.
    """
    named = [(name, "to scale") for name, _ in world.body_mass_scales]
    if world.payload is not None:
        named.append((world.payload.body_name(description), "for the payload"))
    for name, why in named:
        if name not in bodies:
            raise InvalidInputError(
                f"no body {name!r} on {description.name} {why}; its bodies are the URDF's "
                f"links, e.g. {', '.join(sorted(bodies)[:4])}"
            )


def apply_world_difference(
    spec: mujoco.MjSpec, description: RobotDescription, world: WorldDifference, display_group: int
) -> None:
    """Change the robot's MuJoCo spec (soles, actuators and terrain added) as ``world`` says.

    The payload is drawn as its sphere in geom group ``display_group``.

    Raises
    ------
    InvalidInputError
        A body scale or the payload names a body the robot lacks.
    """
    bodies = {body.name: body for body in spec.bodies if body.name != "world"}
    check_world_bodies(world, description, bodies)
    if world.mass_scale != 1.0:
        for body in bodies.values():
            _scale_inertia(body, world.mass_scale)
    for name, factor in world.body_mass_scales:
        _scale_inertia(bodies[name], factor)
    if world.payload is not None:
        payload = world.payload
        carrier = bodies[payload.body_name(description)].add_body(
            name=PAYLOAD_BODY,
            pos=list(payload.offset),
            mass=payload.mass,
            ipos=[0.0, 0.0, 0.0],  # its CoM at its origin (MuJoCo would copy pos here)
            inertia=list(payload.inertia),
            explicitinertial=True,
        )
        carrier.add_geom(  # shown, neither colliding nor weighing
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[PAYLOAD_RADIUS, 0.0, 0.0],
            contype=0,
            conaffinity=0,
            mass=0.0,
            group=display_group,
            rgba=[0.85, 0.45, 0.2, 1.0],
        )
    for geom in spec.geoms:
        if geom.contype == 0 and geom.conaffinity == 0:
            continue  # display only
        if world.friction is not None:
            geom.friction = [world.friction, *list(geom.friction)[1:]]
        if world.contact_solref is not None:
            geom.solref = list(world.contact_solref)
        if world.contact_solimp is not None:
            geom.solimp = list(world.contact_solimp)
    for joint in spec.joints:
        if joint.type == mujoco.mjtJoint.mjJNT_FREE:
            continue
        set_joint_damping(joint, world.joint_damping)
        joint.frictionloss = world.joint_friction
        joint.armature += world.joint_armature


def set_joint_damping(joint: mujoco.MjsJoint, damping: float) -> None:
    """Set a joint's viscous damping [N m s/rad]: a polynomial's linear term in MuJoCo 4."""
    if isinstance(joint.damping, np.ndarray):
        coefficients = np.zeros_like(joint.damping)
        coefficients[0] = damping
        joint.damping = coefficients
    else:
        joint.damping = damping
