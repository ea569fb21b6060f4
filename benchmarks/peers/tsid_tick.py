"""Whole-body control tick of TSID on Talos or G1 standing on both feet.

Run with the TSID environment's Python (``benchmarks/peers/setup.sh`` makes it)::

    benchmarks/peers/.venv-tsid/bin/python benchmarks/peers/tsid_tick.py --robot talos --ticks 1000

Set-up: ``InverseDynamicsFormulationAccForce`` (variables q̈ and contact forces) with, at
priority 0 (hard), both soles as ``Contact6d`` — the four corners of the sole rectangle,
each a 3D force in a friction pyramid (μ = 0.7, 4 facets), normal force in [0, 3000] N,
sole acceleration held at zero (a PD on the sole pose) —, the torque bounds of the URDF
(``TaskActuationBounds``) and joint position, velocity and viability bounds
(``TaskJointPosVelAccBounds``); at priority 1 (weighted), CoM position
(``TaskComEquality``), torso orientation (``TaskSE3Equality`` masked to its angular part)
and the posture of all actuated joints (``TaskJointPosture``), plus TSID's force
regularisation. Solver: ``SolverHQuadProgFast`` (eiquadprog), the fast one TSID ships.

A tick, the timed part: ``computeProblemData`` (Pinocchio's ``computeAllTerms`` for the
new state, every task and constraint), the QP solve and the extraction of q̈ and τ. Between
ticks, untimed, the solved q̈ is integrated over 1 ms, so each tick sees a new state.
Prints one JSON line (see ``peer_common.emit``).
"""

from __future__ import annotations

import os

# Single-threaded, set before NumPy or Pinocchio load a BLAS.
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

import importlib.metadata
import platform

import numpy as np
import pinocchio as pin
import tsid  # type: ignore[import-not-found]  # only in .venv-tsid
from peer_common import (
    ACCELERATION_LIMIT,
    COM_GAINS,
    CONTACT_GAINS,
    DT,
    FORCE_REGULARIZATION,
    FRICTION,
    MAX_NORMAL_FORCE,
    POSTURE_GAINS,
    SIDES,
    TORSO_GAINS,
    FloatArray,
    Options,
    dynamics_urdf,
    emit,
    parse_options,
    reference_posture,
    run_ticks,
    sole_frame,
)

HARD = 0
WEIGHTED = 1


def standing_configuration(
    model: pin.Model, angles: dict[str, float], soles: list[int]
) -> FloatArray:
    """Return q: the reference angles, base upright, the lower sole on the ground (z = 0)."""
    q = pin.neutral(model)
    for name, angle in angles.items():
        if model.existJointName(name):
            q[model.joints[model.getJointId(name)].idx_q] = angle
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    q[2] -= min(data.oMf[frame].translation[2] for frame in soles)
    return np.asarray(q, dtype=np.float64)


class TsidTick:
    """The TSID formulation, its solver and the state they are driven by."""

    def __init__(self, options: Options) -> None:
        robot = options.robot
        self.model = pin.buildModelFromXML(
            dynamics_urdf(robot, options.robots_dir), pin.JointModelFreeFlyer()
        )
        self.wrapper = tsid.RobotWrapper(self.model, tsid.FLOATING_BASE_SYSTEM, False)
        soles = [self.model.getFrameId(sole_frame(side)) for side in SIDES]
        self.q = standing_configuration(
            self.model, reference_posture(robot, options.robots_dir), soles
        )
        self.v = np.zeros(self.model.nv)
        self.time = 0.0
        na = self.model.nv - 6

        self.formulation = tsid.InverseDynamicsFormulationAccForce("tsid", self.wrapper, False)
        self.formulation.computeProblemData(self.time, self.q, self.v)
        data = self.formulation.data()
        self.tasks: list[str] = []

        self.contacts = []
        for side, frame in zip(SIDES, soles, strict=True):
            contact = tsid.Contact6d(
                f"contact-{side}-sole",
                self.wrapper,
                sole_frame(side),
                robot.sole_corners(),
                np.array([0.0, 0.0, 1.0]),
                FRICTION,
                0.0,
                MAX_NORMAL_FORCE,
            )
            contact.setKp(CONTACT_GAINS.kp * np.ones(6))
            contact.setKd(CONTACT_GAINS.kd * np.ones(6))
            contact.setReference(self.wrapper.framePosition(data, frame))
            self.formulation.addRigidContact(contact, FORCE_REGULARIZATION, 1.0, HARD)
            self.contacts.append(contact)
            self.tasks.append(f"{side}_foot_contact_6d_4_corners")

        self.com_task = tsid.TaskComEquality("task-com", self.wrapper)
        self.com_task.setKp(COM_GAINS.kp * np.ones(3))
        self.com_task.setKd(COM_GAINS.kd * np.ones(3))
        self.formulation.addMotionTask(self.com_task, COM_GAINS.weight, WEIGHTED, 0.0)
        self.com_trajectory = tsid.TrajectoryEuclidianConstant("traj-com", self.wrapper.com(data))
        self.com_task.setReference(self.com_trajectory.computeNext())
        self.tasks.append("com_position")

        torso = self.model.getFrameId(robot.torso_link)
        self.torso_task = tsid.TaskSE3Equality("task-torso", self.wrapper, robot.torso_link)
        self.torso_task.setMask(np.array([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]))
        self.torso_task.setKp(TORSO_GAINS.kp * np.ones(6))
        self.torso_task.setKd(TORSO_GAINS.kd * np.ones(6))
        self.formulation.addMotionTask(self.torso_task, TORSO_GAINS.weight, WEIGHTED, 0.0)
        self.torso_trajectory = tsid.TrajectorySE3Constant(
            "traj-torso", self.wrapper.framePosition(data, torso)
        )
        self.torso_task.setReference(self.torso_trajectory.computeNext())
        self.tasks.append("torso_orientation")

        self.posture_task = tsid.TaskJointPosture("task-posture", self.wrapper)
        self.posture_task.setKp(POSTURE_GAINS.kp * np.ones(na))
        self.posture_task.setKd(POSTURE_GAINS.kd * np.ones(na))
        self.formulation.addMotionTask(self.posture_task, POSTURE_GAINS.weight, WEIGHTED, 0.0)
        self.posture_trajectory = tsid.TrajectoryEuclidianConstant("traj-posture", self.q[7:])
        self.posture_task.setReference(self.posture_trajectory.computeNext())
        self.tasks.append("posture_all_joints")

        self.torque_bounds = tsid.TaskActuationBounds("task-torque-bounds", self.wrapper)
        tau_max = np.asarray(self.model.effortLimit[6:], dtype=np.float64)
        self.torque_bounds.setBounds(-tau_max, tau_max)
        self.formulation.addActuationTask(self.torque_bounds, 1.0, HARD, 0.0)
        self.tasks.append("torque_limits")

        self.joint_bounds = tsid.TaskJointPosVelAccBounds(
            "task-joint-bounds", self.wrapper, DT, False
        )
        self.joint_bounds.setPositionBounds(
            np.asarray(self.model.lowerPositionLimit[7:]),
            np.asarray(self.model.upperPositionLimit[7:]),
        )
        self.joint_bounds.setVelocityBounds(np.asarray(self.model.velocityLimit[6:]))
        self.joint_bounds.setAccelerationBounds(ACCELERATION_LIMIT * np.ones(na))
        self.joint_bounds.setImposeBounds(True, True, True, False)
        self.formulation.addMotionTask(self.joint_bounds, 1.0, HARD, 0.0)
        self.tasks.append("joint_position_velocity_limits")

        self.solver = tsid.SolverHQuadProgFast("eiquadprog-fast")
        self.solver.resize(self.formulation.nVar, self.formulation.nEq, self.formulation.nIn)
        self.dv = np.zeros(self.model.nv)
        self.tau = np.zeros(na)

    def tick(self) -> bool:
        """Build and solve the QP for the current state; keep q̈ and τ."""
        problem = self.formulation.computeProblemData(self.time, self.q, self.v)
        solution = self.solver.solve(problem)
        if solution.status != 0:
            return False
        self.dv = self.formulation.getAccelerations(solution)
        self.tau = self.formulation.getActuatorForces(solution)
        return True

    def advance(self) -> None:
        """Integrate the solved q̈ over one period (semi-implicit Euler on the manifold)."""
        self.v = self.v + DT * self.dv
        self.q = pin.integrate(self.model, self.q, DT * self.v)
        self.time += DT


def main() -> None:
    """Run the benchmark and print its JSON line."""
    options = parse_options(__doc__.splitlines()[0])
    bench = TsidTick(options)
    summary = run_ticks(bench.tick, bench.advance, options)
    emit(
        {
            "library": "tsid",
            "version": importlib.metadata.version("tsid"),
            "robot": options.robot.name,
            "nv": int(bench.model.nv),
            **summary,
            "tasks": bench.tasks,
            "solver": "SolverHQuadProgFast (eiquadprog)",
            "qp_size": {
                "variables": int(bench.formulation.nVar),
                "equalities": int(bench.formulation.nEq),
                "inequalities": int(bench.formulation.nIn),
            },
            "pinocchio": pin.__version__,
            "python": platform.python_version(),
        }
    )


if __name__ == "__main__":
    main()
