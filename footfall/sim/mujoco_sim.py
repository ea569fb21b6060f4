"""The MuJoCo simulation of a robot description, driven by joint torques at 1 kHz."""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
import numpy.typing as npt

from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import RobotModelError, SimulationDivergedError
from footfall.footsteps import Terrain
from footfall.robot.description import RobotDescription
from footfall.robot.model import RobotModel
from footfall.sim.bridge import StateBridge
from footfall.sim.mujoco_world import build_mujoco_model
from footfall.sim.signals import TorqueResponse
from footfall.sim.world import NOMINAL, WorldDifference

_DIVERGENCE_WARNINGS = np.array(
    [
        int(mujoco.mjtWarning.mjWARN_BADQPOS),
        int(mujoco.mjtWarning.mjWARN_BADQVEL),
        int(mujoco.mjtWarning.mjWARN_BADQACC),
    ]
)
"""MuJoCo's warnings that it reset an unstable simulation (indices into its counts)."""


class MujocoRobot:
    """A simulated robot: state in the controller's convention, torques in, one step at a time.

    The controller reads the simulator's ground-truth state through the bridge. The robot
    starts in its reference posture standing at z = 0: on stairs, put the first tread at 0.
    """

    def __init__(
        self,
        description: RobotDescription,
        robot: RobotModel,
        terrain: Terrain | None = None,
        visuals: bool = False,
        world: WorldDifference = NOMINAL,
    ) -> None:
        """Build the world; ``visuals`` adds the robot's meshes (for a viewer).

        ``world`` makes the simulated robot, its contacts and its motors differ from the
        controller's model ``robot`` (:mod:`footfall.sim.world`).
        """
        self.model = build_mujoco_model(description, terrain, visuals=visuals, world=world)
        self.data = mujoco.MjData(self.model)
        self.bridge = StateBridge(robot.model, self.model)
        self.dt = float(self.model.opt.timestep)
        self.world = world
        self.motors: TorqueResponse | None = None
        self.root_body = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_BODY, 1)
        self.reset(robot.reference_configuration, np.zeros(robot.nv))

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return float(self.data.time)

    def reset(self, q: npt.ArrayLike, v: npt.ArrayLike) -> None:
        """Set the state from Pinocchio (q, v) and zero time; the motors start afresh."""
        if self.world.changes_actuation:
            self.motors = TorqueResponse(
                self.world.torque_delay, self.world.torque_time_constant, self.dt
            )
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:], self.data.qvel[:] = self.bridge.to_mujoco(q, v)
        mujoco.mj_forward(self.model, self.data)

    def state(self) -> tuple[FloatArray, FloatArray]:
        """Return the current (q, v) in Pinocchio's convention."""
        return self.bridge.to_pinocchio(self.data.qpos, self.data.qvel)

    def ground_reaction_force(self) -> FloatArray:
        """Return the total force [N] (world) the ground exerts on the robot.

        What force sensors in the feet would measure, summed (see
        :meth:`ground_reaction_forces`).
        """
        return self.ground_reaction_forces(())[0]

    def ground_reaction_forces(
        self, bodies: Sequence[int]
    ) -> tuple[FloatArray, tuple[FloatArray, ...]]:
        """Return the ground's force [N] (world) on the robot, and on each of ``bodies``.

        MuJoCo's contact forces of the last step between the terrain (bodies of the world)
        and the robot, in one pass over the contacts: the total, and the part on each
        MuJoCo body of ``bodies`` (a foot's, say).
        """
        total = np.zeros(3)
        parts = [np.zeros(3) for _ in bodies]
        wrench = np.zeros(6)
        for i in range(self.data.ncon):
            contact = self.data.contact[i]
            body1 = self.model.geom_bodyid[contact.geom1]
            body2 = self.model.geom_bodyid[contact.geom2]
            world1, world2 = body1 == 0, body2 == 0
            if world1 == world2:
                continue  # not between the ground and the robot
            mujoco.mj_contactForce(self.model, self.data, i, wrench)
            force = contact.frame.reshape(3, 3).T @ wrench[:3]  # on geom2, along geom1 → geom2
            on_robot = force if world1 else -force
            total += on_robot
            robot_body = body2 if world1 else body1
            for part, body in zip(parts, bodies, strict=True):
                if body == robot_body:
                    part += on_robot
        return total, tuple(parts)

    def body_id(self, name: str) -> int:
        """Return the index of MuJoCo body ``name``.

        Raises
        ------
        RobotModelError
            No such body.
        """
        index = int(mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name))
        if index < 0:
            raise RobotModelError(f"the MuJoCo model has no body {name!r}")
        return index

    def push(self, body: str, force: npt.ArrayLike) -> None:
        """Apply ``force`` [N] (world) at the body's CoM until changed; zeros to stop."""
        index = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, body)
        self.data.xfrc_applied[index, :3] = as_array(force, "force", (3,))

    def impulse(self, body: str, impulse: npt.ArrayLike) -> None:
        """Push: apply ``impulse`` ι [N s] (world) at the body's CoM, instantaneously.

        The generalized velocity jumps by Δv = M⁻¹ J_bᵀ ι (J_b: the translational Jacobian
        of the body's CoM), so a free robot's linear momentum changes by exactly ι. Contact
        reactions to the jump follow in the next steps.
        """
        index = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, body)
        mujoco.mj_forward(self.model, self.data)  # M and its factor at the current state
        jacobian = np.zeros((3, self.model.nv))
        mujoco.mj_jacBodyCom(self.model, self.data, jacobian, None, index)
        generalized = (jacobian.T @ as_array(impulse, "impulse", (3,)))[None]
        change = np.zeros((1, self.model.nv))
        mujoco.mj_solveM(self.model, self.data, change, generalized)
        self.data.qvel[:] += change[0]

    def step(self, joint_torques: npt.ArrayLike) -> None:
        """Hold ``joint_torques`` [N m] (model order) for one time step.

        With a torque delay or response in the world, the motors hold what they make of
        the commands so far (:class:`~footfall.sim.signals.TorqueResponse`).

        Raises
        ------
        SimulationDivergedError
            MuJoCo found a non-finite or huge position, velocity or acceleration (and
            reset the state).
        """
        applied = joint_torques if self.motors is None else self.motors(joint_torques)
        self.data.ctrl[:] = self.bridge.torques_to_controls(applied)
        before = self.data.warning.number[_DIVERGENCE_WARNINGS].tolist()
        time = self.data.time
        mujoco.mj_step(self.model, self.data)
        after = self.data.warning.number[_DIVERGENCE_WARNINGS].tolist()
        if after != before:
            raise SimulationDivergedError(
                f"MuJoCo's state became non-finite or huge at t = {time:.3f} s (it reset it)"
            )
