"""The controller's rigid-body model: Pinocchio with a free-flyer base, always current.

:class:`RobotModel` owns a Pinocchio model, loaded by Pinocchio's Python bindings, and the
same model rebuilt in :mod:`footfall._core` (``RigidBodyDynamics``), whose Pinocchio
algorithms are compiled with it: one :meth:`RobotModel.update` runs there, for a
configuration q and velocity v, everything a control tick needs; the accessors only read
the results. Conventions (Pinocchio's): q = [base position (world) [m], base quaternion
xyzw, joint angles [rad]]; v = [base linear and angular velocity in the *base* frame, joint
rates]. Frame Jacobians and drifts are *hybrid* (LOCAL_WORLD_ALIGNED): velocities of the
frame origin expressed in world axes, linear rows first.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from footfall import _core
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError, RobotModelError
from footfall.robot.description import FootDescription, RobotDescription, robot_file
from footfall.robot.inertia import InertiaRepair
from footfall.robot.urdf import dynamics_urdf


def compiled_dynamics(model: pin.Model) -> _core.RigidBodyDynamics:
    """Return ``model`` rebuilt in :mod:`footfall._core`: joints, inertias, armature, frames.

    Frame ids agree with ``model``'s.

    Raises
    ------
    InvalidInputError
        A joint of a kind the compiled model does not take (it takes free-flyer, revolute
        and prismatic joints: those of a URDF), named.
    """
    joints = []
    for index in range(1, model.njoints):
        joint, placement, inertia = (
            model.joints[index],
            model.jointPlacements[index],
            model.inertias[index],
        )
        kind = joint.shortname()
        axis = np.array(joint.extract().axis) if "Unaligned" in kind else np.zeros(3)
        joints.append(
            _core.JointSpec(
                model.names[index],
                kind,
                axis,
                int(model.parents[index]),
                placement.rotation,
                placement.translation,
                float(inertia.mass),
                inertia.lever,
                inertia.inertia,
            )
        )
    frames = [
        _core.FrameSpec(
            frame.name,
            int(frame.parentJoint),
            int(frame.parentFrame),
            frame.placement.rotation,
            frame.placement.translation,
            int(frame.type),
        )
        for frame in list(model.frames)[1:]  # frame 0, the universe, comes with every model
    ]
    dynamics = _core.RigidBodyDynamics(joints, frames, np.array(model.armature, dtype=np.float64))
    sizes = (dynamics.nq, dynamics.nv, dynamics.nframes)
    if sizes != (model.nq, model.nv, model.nframes):
        raise InvalidInputError(
            f"the compiled model has nq, nv, nframes = {sizes}, the model "
            f"{(model.nq, model.nv, model.nframes)}"
        )
    return dynamics


def sole_frame_name(description: RobotDescription, side: str) -> str:
    """Return the name footfall gives the sole frame of foot ``side`` ("left"/"right")."""
    return f"footfall_{side}_sole"


class RobotModel:
    """Pinocchio model of one robot, with sole frames added, and its compiled twin.

    Parameters
    ----------
    description
        The robot.

    Attributes
    ----------
    inertia_repairs
        What was repaired in the URDF's inertias (``RobotDescription.repair_inertias``),
        link by link; empty when nothing was.

    Raises
    ------
    RobotModelError
        The URDF lacks a frame or a joint the description names.
    InertiaError
        The URDF has inertias MuJoCo refuses and the description asks for no repair.
    """

    def __init__(self, description: RobotDescription) -> None:
        self.description = description
        urdf = dynamics_urdf(description)
        self.inertia_repairs: tuple[InertiaRepair, ...] = urdf.repairs
        self.model = pin.buildModelFromXML(urdf.text, pin.JointModelFreeFlyer())
        for side, foot in (("left", description.left_foot), ("right", description.right_foot)):
            self._add_sole(sole_frame_name(description, side), foot)
        self._set_armature(description.armature)
        try:
            self._dynamics = compiled_dynamics(self.model)
        except InvalidInputError as error:
            raise RobotModelError(f"{description.name}: {error}") from None
        self._frame_ids: dict[str, int] = {}
        self.total_mass = float(pin.computeTotalMass(self.model))
        self.reference_configuration = self._reference_configuration()
        self.torque_limits: FloatArray = np.array(self.model.effortLimit[6:], dtype=np.float64)
        self.joint_names: tuple[str, ...] = tuple(self.model.names[2:])
        self._results: dict[str, FloatArray] = {}
        self._jacobians: dict[str, FloatArray] = {}
        self._drifts: dict[str, FloatArray] = {}
        self.update(self.reference_configuration, np.zeros(self.model.nv))

    def _add_sole(self, name: str, foot: FootDescription) -> None:
        if not self.model.existFrame(foot.parent_frame):
            raise RobotModelError(
                f"the URDF of {self.description.name} has no frame {foot.parent_frame!r} for a foot"
            )
        parent_id = self.model.getFrameId(foot.parent_frame)
        parent = self.model.frames[parent_id]
        offset = pin.SE3(np.eye(3), np.array(foot.sole_offset, dtype=np.float64))
        frame = pin.Frame(
            name, parent.parentJoint, parent_id, parent.placement * offset, pin.FrameType.OP_FRAME
        )
        self.model.addFrame(frame)

    def _set_armature(self, armature: dict[str, float]) -> None:
        """Add the motors' reflected inertias to M's diagonal (Pinocchio's ``armature``)."""
        values = np.zeros(self.model.nv)
        for joint, inertia in armature.items():
            index = self.model.getJointId(joint) if self.model.existJointName(joint) else 0
            if index == 0 or self.model.joints[index].nv != 1:
                raise RobotModelError(
                    f"{self.description.name} has no one-axis joint {joint!r} for its armature"
                )
            values[self.model.idx_vs[index]] = inertia
        self.model.armature = values

    def _reference_configuration(self) -> FloatArray:
        """Return the reference posture: the SRDF's, overridden by the description's angles."""
        q = pin.neutral(self.model)
        d = self.description
        if d.srdf is not None and d.posture_name is not None:
            srdf = robot_file(d.srdf)
            pin.loadReferenceConfigurations(self.model, str(srdf))
            if d.posture_name not in self.model.referenceConfigurations:
                raise RobotModelError(f"{srdf} has no configuration {d.posture_name!r}")
            q = np.array(self.model.referenceConfigurations[d.posture_name])
        for joint, angle in d.posture.items():
            if not self.model.existJointName(joint):
                raise RobotModelError(f"{d.name} has no joint {joint!r} for its posture")
            q[self.model.idx_qs[self.model.getJointId(joint)]] = angle
        # Stand the lower sole on the ground (z = 0).
        data = self.model.createData()
        pin.framesForwardKinematics(self.model, data, q)
        heights = [
            data.oMf[self.model.getFrameId(sole_frame_name(d, s))].translation[2]
            for s in ("left", "right")
        ]
        q[2] -= min(heights)
        return np.asarray(q, dtype=np.float64)

    @property
    def nq(self) -> int:
        """Configuration size."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Velocity size (6 + joints)."""
        return int(self.model.nv)

    def frame_id(self, name: str) -> int:
        """Return the id of frame ``name``.

        Raises
        ------
        RobotModelError
            No such frame.
        """
        frame = self._frame_ids.get(name)
        if frame is None:
            if not self.model.existFrame(name):
                raise RobotModelError(f"{self.description.name} has no frame {name!r}")
            frame = self._frame_ids[name] = int(self.model.getFrameId(name))
        return frame

    def leg_joints(self) -> npt.NDArray[np.bool_]:
        """Return, per actuated joint, whether it lies between the base and a sole."""
        legs = np.zeros(self.nv - 6, dtype=bool)
        for side in ("left", "right"):
            sole = self.model.frames[self.frame_id(sole_frame_name(self.description, side))]
            j = sole.parentJoint
            while j > 1:  # 0: the universe, 1: the free-flyer base
                start = self.model.idx_vs[j] - 6
                legs[start : start + self.model.nvs[j]] = True
                j = self.model.parents[j]
        return legs

    def joint_index(self, name: str) -> int:
        """Return the index of joint ``name`` among the actuated joints (τ, q[7:], v[6:]).

        Raises
        ------
        RobotModelError
            No such joint.
        """
        if name not in self.joint_names:
            raise RobotModelError(f"{self.description.name} has no joint {name!r}")
        return self.joint_names.index(name)

    def update(self, q: npt.ArrayLike, v: npt.ArrayLike) -> None:
        """Compute, for q and v, all that the accessors return.

        Kinematics with zero acceleration (so frame accelerations are the drifts J̇v),
        joint Jacobians, frame placements, the mass matrix M (CRBA, symmetrised) and its
        inverse, the nonlinear effects h = C v + g, the CoM with its velocity and Jacobian,
        and the centroidal momentum matrix with its drift. The model keeps copies of q and
        v; the arrays the accessors return are read-only.

        Raises
        ------
        ShapeMismatchError, NonFiniteValueError
            Bad q or v.
        """
        self._dynamics.update(q, v)  # which checks them as footfall._checks.as_array would
        # Read from the core on first use, then shared by every reader of this tick.
        self._results.clear()
        self._jacobians.clear()
        self._drifts.clear()

    def _result(self, name: str) -> FloatArray:
        """Return the core's result ``name`` of the last update (read once, then shared)."""
        result = self._results.get(name)
        if result is None:
            result = self._results[name] = getattr(self._dynamics, name)()  # read-only
        return result

    @property
    def compiled(self) -> _core.RigidBodyDynamics:
        """The compiled model that :meth:`update` runs (the whole-body QP reads it in C++)."""
        return self._dynamics

    @property
    def q(self) -> FloatArray:
        """The configuration of the last update (a copy)."""
        configuration: FloatArray = self._dynamics.configuration()
        return configuration

    @property
    def v(self) -> FloatArray:
        """The velocity of the last update (a copy)."""
        velocity: FloatArray = self._dynamics.velocity()
        return velocity

    @property
    def mass_matrix(self) -> FloatArray:
        """M(q), shape (nv, nv) [kg, kg m, kg m²]."""
        return self._result("mass_matrix")

    @property
    def inverse_mass_matrix(self) -> FloatArray:
        """M(q)⁻¹, shape (nv, nv), symmetric."""
        return self._result("inverse_mass_matrix")

    @property
    def nonlinear_effects(self) -> FloatArray:
        """h(q, v) = C(q, v) v + g(q), shape (nv,) [N, N m]."""
        return self._result("nonlinear_effects")

    @property
    def com(self) -> FloatArray:
        """CoM position in the world [m]."""
        return self._result("com")

    @property
    def com_velocity(self) -> FloatArray:
        """CoM velocity in the world [m/s]."""
        return self._result("com_velocity")

    @property
    def com_jacobian(self) -> FloatArray:
        """J_com with ċ = J_com v, shape (3, nv)."""
        return self._result("com_jacobian")

    @property
    def centroidal_matrix(self) -> FloatArray:
        """A_g: [linear; angular] momentum about the CoM = A_g v, shape (6, nv)."""
        return self._result("centroidal_matrix")

    @property
    def centroidal_drift(self) -> FloatArray:
        """Ȧ_g v [N, N m], shape (6,): the momentum rate at zero acceleration."""
        return self._result("centroidal_drift")

    def frame_placement(self, name: str) -> pin.SE3:
        """Return the world placement of frame ``name`` (a copy: later updates leave it)."""
        frame = self.frame_id(name)
        return pin.SE3(
            self._dynamics.frame_rotation(frame), self._dynamics.frame_translation(frame)
        )

    def frame_jacobian(self, name: str) -> FloatArray:
        """Return the hybrid Jacobian of frame ``name``, shape (6, nv), linear rows first.

        Read-only: computed once per update and shared by every caller of that tick.
        """
        jacobian = self._jacobians.get(name)
        if jacobian is None:
            jacobian = self._dynamics.frame_jacobian(self.frame_id(name))
            self._jacobians[name] = jacobian
        return jacobian

    def frame_drift(self, name: str) -> FloatArray:
        """Return J̇v of frame ``name`` [m/s², rad/s²]: its classical acceleration at q̈ = 0.

        Hybrid frame, linear first; the linear part includes the centripetal term ω × ṗ.
        Read-only, shared like :meth:`frame_jacobian`.
        """
        drift = self._drifts.get(name)
        if drift is None:
            drift = self._dynamics.frame_drift(self.frame_id(name))
            self._drifts[name] = drift
        return drift
