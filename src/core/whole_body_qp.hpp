// One tick's weighted QP of the whole-body controller (thesis chapter 4), built in C++ from
// the compiled rigid-body model: the active contacts' maps (4.1)–(4.4), the input dynamics
// (4.5)–(4.7), the contacts' and tasks' rows (4.8) and the QP (4.28)–(4.31).
//
// Python (footfall.wbc.controller) drives it per tick: begin() with the active contacts,
// then one add_*() per task, then problem(). The formulas are those of wbc.hpp; this class
// only feeds them the model's results without a round trip through Python.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "constraint_attractor.hpp"
#include "rigid_body.hpp"
#include "wbc.hpp"

namespace footfall {

// A contact that may become active: its frame, wrench basis B (6 × k, sole frame) and the
// weight of its zero-acceleration rows, per unit of input change.
struct ContactSpec {
  Eigen::Index frame;
  Matrix basis;
  double weight;
};

class WholeBodyQp {
 public:
  // The regularization weights (4.28) of torques and forces, τ_max per joint (infinite: no
  // bound), ρ_max, and the joints' limits with their attractors' gains (Sec. 3.3).
  WholeBodyQp(RigidBodyDynamics& model, std::vector<ContactSpec> contacts,
              double torque_regularization, double force_regularization,
              const Vector& torque_limits, double max_contact_force, MotionLimits joint_limits,
              const AttractorGains& attractor_gains);

  // Start a tick (after the model's update) with the contacts ``active`` (indices into the
  // constructor's list): their maps, the input dynamics with an optional known CoM force,
  // and their stance rows (zero sole acceleration).
  void begin(const std::vector<int>& active, const std::optional<Vector3>& com_force);

  // A task's rows, given in full.
  void add_rows(const Ref<Matrix>& D, const Ref<Vector>& d, const Ref<Vector>& weights);
  // (4.21), (4.24): a_des for rows [first, first + count) of the frame's hybrid acceleration.
  void add_frame_rows(Eigen::Index frame, Eigen::Index first, Eigen::Index count,
                      const Ref<Vector>& desired, const Ref<Vector>& weights,
                      bool per_input_change);
  // The frame task (4.14)–(4.25): its rows towards ``target`` from the frame's placement and
  // velocity (frame_task_acceleration), weights per unit of input change.
  void add_frame_task(Eigen::Index frame, Eigen::Index first, Eigen::Index count,
                      const FrameTarget& target, const FrameGains& gains,
                      const Ref<Vector>& weights);
  // (4.11): the CoM wrench [F; τ] of the contact forces, D = [0, ^comA_ρ].
  void add_wrench_rows(const Ref<Vector>& desired, const Ref<Vector>& weights);
  // The CoM wrench task (4.9)–(4.13): F_ext,des and the angular momentum's damping k_h,l.
  void add_wrench_task(const Vector3& force, double gain, const Ref<Vector>& weights);
  // (4.27): q̈_act,des = S_post q̈, D = the joint rows of Q.
  void add_joint_rows(const Ref<Vector>& desired, const Ref<Vector>& weights,
                      bool per_input_change);
  // The posture task (4.26)–(4.27), weights per squared joint acceleration.
  void add_posture_task(const Ref<Vector>& reference, double k_p, double k_d,
                        const Ref<Vector>& weights);

  // (4.30)–(4.31); with ``joint_limits``, the joint accelerations q̈_act = q̈_MB,act + Q_act u
  // bounded by the attractors of the joints' limits (3.9)–(3.12) at the model's state. The
  // matrices are this builder's (their buffers reused tick after tick) until the next call,
  // or until a DaqpWorkspace takes H and A (handing its previous buffers back in their place).
  QpMatrices& problem(bool joint_limits);

  Eigen::Index n_act() const { return n_act_; }
  Eigen::Index n_u() const { return n_act_ + maps_.com_wrench.cols(); }
  std::size_t row_blocks() const { return count_; }
  const TaskRows& rows(std::size_t block) const;
  const ContactMaps& maps() const { return maps_; }
  const InputDynamics& dynamics() const { return dynamics_; }

 private:
  TaskRows& next_rows();

  RigidBodyDynamics& model_;
  std::vector<ContactSpec> contacts_;
  double torque_regularization_, force_regularization_, max_contact_force_;
  Vector torque_limits_;
  MotionLimits joint_limits_;
  AttractorGains attractor_gains_;
  Eigen::Index n_act_;
  ContactMaps maps_;
  InputDynamics dynamics_;
  std::vector<TaskRows> rows_;  // the first count_ are this tick's, in the order added
  std::size_t count_ = 0;
  StackedRows stacked_;  // problem()'s buffers
  QpMatrices qp_;
};

}  // namespace footfall
