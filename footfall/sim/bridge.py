"""State and torque conversion between MuJoCo and the controller's Pinocchio model.

The one place that knows both conventions (checked both ways by ``test_mujoco_model.py``):

| | Pinocchio q, v | MuJoCo qpos, qvel |
| --- | --- | --- |
| base orientation | quaternion x, y, z, w | quaternion w, x, y, z |
| base linear velocity | in the base frame | in the world frame |
| base angular velocity | in the base frame | in the base frame |
| joints | Pinocchio's joint order | MuJoCo's (differs for Talos) |

Joints are matched by name.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import DegenerateQuaternionError, RobotModelError

MIN_QUATERNION_NORM = 1e-6
"""Smallest norm of a base quaternion taken for an orientation (and normalised)."""


class StateBridge:
    """Converts states and torques between a Pinocchio and a MuJoCo model of one robot."""

    def __init__(self, model: pin.Model, mj_model: mujoco.MjModel) -> None:
        self.nq, self.nv = int(model.nq), int(model.nv)
        if (mj_model.nq, mj_model.nv) != (self.nq, self.nv):
            raise RobotModelError(
                f"model sizes differ: Pinocchio nq={self.nq}, nv={self.nv}; MuJoCo "
                f"nq={mj_model.nq}, nv={mj_model.nv}"
            )
        mj_q, mj_v, pin_q, pin_v = [], [], [], []
        for j in range(mj_model.njnt):
            if mj_model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
                continue
            name = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, j)
            if not model.existJointName(name):
                raise RobotModelError(f"MuJoCo joint {name!r} is not in the Pinocchio model")
            joint = model.getJointId(name)
            mj_q.append(mj_model.jnt_qposadr[j])
            mj_v.append(mj_model.jnt_dofadr[j])
            pin_q.append(model.idx_qs[joint])
            pin_v.append(model.idx_vs[joint])
        self._mj_q, self._mj_v = np.array(mj_q), np.array(mj_v)
        self._pin_q, self._pin_v = np.array(pin_q), np.array(pin_v)
        # Actuator k drives MuJoCo joint dof mj_model.actuator_trnid[k]; map it to v order.
        dof_to_pin = {int(m): int(p) for m, p in zip(mj_v, pin_v, strict=True)}
        joint_dof = mj_model.jnt_dofadr[mj_model.actuator_trnid[:, 0]]
        self._actuated = np.array([dof_to_pin[int(d)] for d in joint_dof])

    @staticmethod
    def _base_rotation(quaternion_xyzw: FloatArray) -> FloatArray:
        """Return the base's rotation matrix of a quaternion, normalised first.

        Raises
        ------
        DegenerateQuaternionError
            A quaternion too close to zero to stand for an orientation.
        """
        norm = math.sqrt(float(quaternion_xyzw @ quaternion_xyzw))
        if norm < MIN_QUATERNION_NORM:
            raise DegenerateQuaternionError(
                f"the base quaternion (x, y, z, w) = {quaternion_xyzw} has norm {norm:.3g}: "
                "an orientation needs a unit quaternion, e.g. (0, 0, 0, 1) for none"
            )
        return np.asarray(pin.Quaternion(quaternion_xyzw).normalized().toRotationMatrix())

    def to_pinocchio(
        self, qpos: npt.ArrayLike, qvel: npt.ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Return Pinocchio (q, v) for MuJoCo (qpos, qvel)."""
        qm = as_array(qpos, "qpos", (self.nq,))
        vm = as_array(qvel, "qvel", (self.nv,))
        q, v = np.empty(self.nq), np.empty(self.nv)
        q[0:3] = qm[0:3]
        q[3:7] = qm[[4, 5, 6, 3]]  # wxyz → xyzw
        R = self._base_rotation(q[3:7])
        v[0:3] = R.T @ vm[0:3]  # world → base frame
        v[3:6] = vm[3:6]  # both in the base frame
        q[self._pin_q] = qm[self._mj_q]
        v[self._pin_v] = vm[self._mj_v]
        return q, v

    def to_mujoco(self, q: npt.ArrayLike, v: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Return MuJoCo (qpos, qvel) for Pinocchio (q, v)."""
        qp = as_array(q, "q", (self.nq,))
        vp = as_array(v, "v", (self.nv,))
        qm, vm = np.empty(self.nq), np.empty(self.nv)
        qm[0:3] = qp[0:3]
        qm[3:7] = qp[[6, 3, 4, 5]]  # xyzw → wxyz
        vm[0:3] = self._base_rotation(qp[3:7]) @ vp[0:3]  # base → world frame
        vm[3:6] = vp[3:6]
        qm[self._mj_q] = qp[self._pin_q]
        vm[self._mj_v] = vp[self._pin_v]
        return qm, vm

    def velocity_map(self, q: npt.ArrayLike) -> FloatArray:
        """Return T with qvel = T v at configuration q, shape (nv, nv)."""
        qp = as_array(q, "q", (self.nq,))
        T = np.zeros((self.nv, self.nv))
        T[0:3, 0:3] = self._base_rotation(qp[3:7])
        T[3:6, 3:6] = np.eye(3)
        T[self._mj_v, self._pin_v] = 1.0
        return T

    def torques_to_controls(self, joint_torques: npt.ArrayLike) -> FloatArray:
        """Return MuJoCo ``ctrl`` for joint torques τ [N m] in Pinocchio order (v[6:])."""
        tau = as_array(joint_torques, "joint_torques", (self.nv - 6,))
        return tau[self._actuated - 6]
