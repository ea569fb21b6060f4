"""Whole-body control tick of PlaCo's dynamics solver on Talos or G1 standing on both feet.

Run with the PlaCo environment's Python (``benchmarks/peers/setup.sh`` makes it)::

    benchmarks/peers/.venv-placo/bin/python benchmarks/peers/placo_tick.py --robot g1 --ticks 1000

Set-up: ``placo.DynamicsSolver`` (variables q̈ and one 6D wrench per contact; τ is an
affine expression of them through the equations of motion) with both soles as planar
contacts (``add_planar_contact`` on a hard frame task: sole acceleration held at zero by a
PD on the sole pose; unilateral, ZMP inside the sole rectangle, friction pyramid μ = 0.7 on
the resultant force), torque limits (``enable_torque_limits``) and joint limits
(``enable_joint_limits``: position, through a velocity bound that lets each joint brake at
PlaCo's default 1 rad/s²); soft tasks CoM position (``add_com_task``), torso orientation
(``add_orientation_task``) and the posture of all actuated joints (``add_joints_task``),
plus PlaCo's torque and force regularisation. Solver: PlaCo's ``Problem`` (eiquadprog
after eliminating the equalities).

A tick, the timed part: ``update_kinematics`` (frame placements, Jacobians and their time
variation for the new state) and ``solve`` (mass matrix, non-linear effects, every task and
contact, the QP and its solution). Between ticks, untimed, the solved q̈ is integrated over
1 ms, so each tick sees a new state. Prints one JSON line (see ``peer_common.emit``).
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
import placo  # type: ignore[import-not-found]  # only in .venv-placo
from peer_common import (
    COM_GAINS,
    CONTACT_GAINS,
    DT,
    FORCE_REGULARIZATION,
    FRICTION,
    POSTURE_GAINS,
    SIDES,
    TORQUE_REGULARIZATION,
    TORSO_GAINS,
    Options,
    TaskGains,
    dynamics_urdf,
    emit,
    parse_options,
    reference_posture,
    run_ticks,
    sole_frame,
)


def configure(task: placo.DynamicsTask, name: str, priority: str, gains: TaskGains) -> None:
    """Name a task, set its priority ("hard"/"soft"), weight and PD gains."""
    task.configure(name, priority, gains.weight)
    task.kp = gains.kp
    task.kd = gains.kd


class PlacoTick:
    """The PlaCo robot, its dynamics solver and their tasks."""

    def __init__(self, options: Options) -> None:
        robot = options.robot
        urdf_path = options.robots_dir / robot.urdf
        # The path only names the model folder; the model is built from the text given.
        self.robot = placo.RobotWrapper(
            str(urdf_path),
            placo.Flags.ignore_collisions,
            dynamics_urdf(robot, options.robots_dir),
        )
        self.joint_names = list(self.robot.joint_names())
        angles = reference_posture(robot, options.robots_dir)
        posture = {name: angles.get(name, 0.0) for name in self.joint_names}
        for name, angle in posture.items():
            self.robot.set_joint(name, angle)
        self.robot.update_kinematics()
        ground = min(self.robot.get_T_world_frame(sole_frame(side))[2, 3] for side in SIDES)
        base = self.robot.get_T_world_fbase()
        base[2, 3] -= ground
        self.robot.set_T_world_fbase(base)
        self.robot.update_kinematics()

        self.solver = placo.DynamicsSolver(self.robot)
        self.solver.dt = DT
        self.solver.mask_fbase(False)
        self.solver.torque_cost = TORQUE_REGULARIZATION
        self.tasks: list[str] = []

        self.contacts = []
        for side in SIDES:
            frame = sole_frame(side)
            foot = self.solver.add_frame_task(frame, self.robot.get_T_world_frame(frame))
            foot.configure(f"{side}-sole", "hard", 1.0, 1.0)
            for part in (foot.position(), foot.orientation()):
                part.kp = CONTACT_GAINS.kp
                part.kd = CONTACT_GAINS.kd
            contact = self.solver.add_planar_contact(foot)
            contact.length = robot.sole_length
            contact.width = robot.sole_width
            contact.mu = FRICTION
            contact.weight_forces = FORCE_REGULARIZATION
            self.contacts.append(contact)
            self.tasks.append(f"{side}_foot_planar_contact")

        com = self.solver.add_com_task(self.robot.com_world())
        configure(com, "com", "soft", COM_GAINS)
        self.tasks.append("com_position")

        torso = self.solver.add_orientation_task(
            robot.torso_link, self.robot.get_T_world_frame(robot.torso_link)[:3, :3]
        )
        configure(torso, "torso", "soft", TORSO_GAINS)
        self.tasks.append("torso_orientation")

        joints = self.solver.add_joints_task()
        joints.set_joints(posture)
        configure(joints, "posture", "soft", POSTURE_GAINS)
        self.tasks.append("posture_all_joints")

        self.solver.enable_torque_limits(True)
        self.tasks.append("torque_limits")
        self.solver.enable_joint_limits(True)
        self.tasks.append("joint_position_limits")
        self.qdd = np.zeros(self.robot.model.nv)

        # Keep the task objects alive: the solver holds references to them.
        self._keep = (com, torso, joints)

    def tick(self) -> bool:
        """Update the kinematics for the current state, build and solve the QP."""
        self.robot.update_kinematics()
        result = self.solver.solve(False)
        if not result.success:
            return False
        self.qdd = result.qdd
        return True

    def advance(self) -> None:
        """Integrate the solved q̈ over one period (PlaCo's own integrator)."""
        self.robot.state.qdd = self.qdd
        self.robot.integrate(DT)


def main() -> None:
    """Run the benchmark and print its JSON line."""
    options = parse_options(__doc__.splitlines()[0])
    bench = PlacoTick(options)
    summary = run_ticks(bench.tick, bench.advance, options)
    emit(
        {
            "library": "placo",
            "version": importlib.metadata.version("placo"),
            "robot": options.robot.name,
            "nv": int(bench.robot.model.nv),
            **summary,
            "tasks": bench.tasks,
            "solver": "placo Problem (eiquadprog)",
            "pinocchio": pin.__version__,
            "python": platform.python_version(),
        }
    )


if __name__ == "__main__":
    main()
