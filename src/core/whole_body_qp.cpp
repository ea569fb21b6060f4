// One tick's weighted QP from the compiled model (whole_body_qp.hpp).
#include "whole_body_qp.hpp"

#include <string>
#include <utility>

namespace footfall {

WholeBodyQp::WholeBodyQp(RigidBodyDynamics& model, std::vector<ContactSpec> contacts,
                         double torque_regularization, double force_regularization,
                         const Vector& torque_limits, double max_contact_force,
                         MotionLimits joint_limits, const AttractorGains& attractor_gains)
    : model_(model),
      contacts_(std::move(contacts)),
      torque_regularization_(torque_regularization),
      force_regularization_(force_regularization),
      max_contact_force_(max_contact_force),
      torque_limits_(torque_limits),
      joint_limits_(std::move(joint_limits)),
      attractor_gains_(attractor_gains),
      n_act_(model.nv() - 6) {
  if (!(torque_regularization > 0.0 && force_regularization > 0.0))
    throw InvalidInput("regularization weights must be positive (4.28)");
  if (torque_limits.size() != n_act_) throw InvalidInput("one torque limit per joint");
  if (joint_limits_.position_lower.size() != n_act_)
    throw InvalidInput("one position and velocity limit per joint");
  for (const ContactSpec& contact : contacts_)
    if (contact.frame < 0 || contact.frame >= model.nframes() || contact.basis.rows() != 6)
      throw InvalidInput("a contact needs a frame of the model and a 6-row wrench basis");
}

void WholeBodyQp::begin(const std::vector<int>& active, const std::optional<Vector3>& com_force) {
  std::vector<SoleState> soles;
  soles.reserve(active.size());
  for (const int index : active) {
    if (index < 0 || static_cast<std::size_t>(index) >= contacts_.size())
      throw InvalidInput("no contact " + std::to_string(index));
    const ContactSpec& contact = contacts_[static_cast<std::size_t>(index)];
    soles.push_back({model_.frame_rotation(contact.frame), model_.frame_translation(contact.frame),
                     model_.frame_jacobian(contact.frame), contact.basis});
  }
  maps_ = contact_maps(soles, model_.com(), model_.nv());
  dynamics_ = input_dynamics(model_.inverse_mass_matrix(), model_.nonlinear_effects(),
                             maps_.generalized, model_.com_jacobian(), com_force);
  count_ = 0;
  const Eigen::Matrix<double, 6, 1> rest = Eigen::Matrix<double, 6, 1>::Zero();
  for (const int index : active) {
    const ContactSpec& contact = contacts_[static_cast<std::size_t>(index)];
    add_frame_rows(contact.frame, 0, 6, rest, Vector::Constant(6, contact.weight), true);
  }
}

TaskRows& WholeBodyQp::next_rows() {
  if (count_ == rows_.size()) rows_.emplace_back();
  return rows_[count_++];
}

void WholeBodyQp::add_rows(const Ref<Matrix>& D, const Ref<Vector>& d, const Ref<Vector>& weights) {
  if (D.cols() != n_u() || d.size() != D.rows() || weights.size() != D.rows())
    throw InvalidInput("task rows of inconsistent shapes");
  next_rows() = TaskRows{D, d, weights};
}

void WholeBodyQp::add_frame_rows(Eigen::Index frame, Eigen::Index first, Eigen::Index count,
                                 const Ref<Vector>& desired, const Ref<Vector>& weights,
                                 bool per_input_change) {
  if (first < 0 || count < 1 || first + count > 6 || desired.size() != count ||
      weights.size() != count)
    throw InvalidInput("frame rows of inconsistent shapes");
  const Matrix& jacobian = model_.frame_jacobian(frame);
  const Eigen::Matrix<double, 6, 1>& drift = model_.frame_drift(frame);
  next_rows() = acceleration_rows(jacobian.middleRows(first, count), drift.segment(first, count),
                                  desired, dynamics_.Q, dynamics_.multibody_acceleration, weights,
                                  per_input_change);
}

void WholeBodyQp::add_frame_task(Eigen::Index frame, Eigen::Index first, Eigen::Index count,
                                 const FrameTarget& target, const FrameGains& gains,
                                 const Ref<Vector>& weights) {
  const Eigen::Matrix<double, 6, 1> velocity = model_.frame_jacobian(frame) * model_.velocity();
  const Vector desired =
      frame_task_acceleration(model_.frame_rotation(frame), model_.frame_translation(frame),
                              velocity, first, count, target, gains);
  add_frame_rows(frame, first, count, desired, weights, true);
}

void WholeBodyQp::add_wrench_rows(const Ref<Vector>& desired, const Ref<Vector>& weights) {
  if (desired.size() != 6 || weights.size() != 6)
    throw InvalidInput("CoM wrench rows need 6 targets and 6 weights");
  TaskRows& rows = next_rows();
  rows.D.setZero(6, n_u());
  rows.D.rightCols(maps_.com_wrench.cols()) = maps_.com_wrench;
  rows.d = desired;
  rows.weights = weights;
}

void WholeBodyQp::add_wrench_task(const Vector3& force, double gain, const Ref<Vector>& weights) {
  add_wrench_rows(com_wrench_target(force, model_.centroidal_matrix(), model_.velocity(), gain),
                  weights);
}

void WholeBodyQp::add_posture_task(const Ref<Vector>& reference, double k_p, double k_d,
                                   const Ref<Vector>& weights) {
  add_joint_rows(posture_acceleration(model_.configuration().tail(n_act_),
                                      model_.velocity().tail(n_act_), reference, k_p, k_d),
                 weights, false);
}

void WholeBodyQp::add_joint_rows(const Ref<Vector>& desired, const Ref<Vector>& weights,
                                 bool per_input_change) {
  if (desired.size() != n_act_ || weights.size() != n_act_)
    throw InvalidInput("joint rows need one target and one weight per joint");
  TaskRows& rows = next_rows();
  rows.D = dynamics_.Q.bottomRows(n_act_);
  rows.d = desired - dynamics_.multibody_acceleration.tail(n_act_);
  rows.weights = per_input_change ? input_change_weights(rows.D, weights) : Vector(weights);
}

const TaskRows& WholeBodyQp::rows(std::size_t block) const {
  if (block >= count_) throw InvalidInput("no row block " + std::to_string(block));
  return rows_[block];
}

QpMatrices& WholeBodyQp::problem(bool joint_limits) {
  if (count_ == 0) throw InvalidInput("a QP needs at least one task");
  const Eigen::Index n = n_u(), n_rho = n - n_act_;
  Vector regularization(n);  // (4.28)
  regularization << Vector::Constant(n_act_, torque_regularization_),
      Vector::Constant(n_rho, force_regularization_);
  std::vector<Ref<Matrix>> maps;
  std::vector<Ref<Vector>> targets, weights;
  maps.reserve(count_);
  targets.reserve(count_);
  weights.reserve(count_);
  for (std::size_t i = 0; i < count_; ++i) {
    maps.emplace_back(rows_[i].D);
    targets.emplace_back(rows_[i].d);
    weights.emplace_back(rows_[i].weights);
  }
  QpMatrices& qp = qp_;
  assemble(maps, targets, weights, regularization, stacked_, qp.H, qp.f);
  qp.lower.resize(n);
  qp.upper.resize(n);
  qp.lower << -torque_limits_, Vector::Zero(n_rho);
  qp.upper << torque_limits_, Vector::Constant(n_rho, max_contact_force_);
  if (!joint_limits) {
    qp.A.resize(0, n);
    qp.a_lower.resize(0);
    qp.a_upper.resize(0);
    return qp;
  }
  // (3.11)–(3.12) on q̈_act = q̈_MB,act + Q_act u.
  const AccelerationBounds bounds =
      acceleration_bounds(model_.configuration().tail(n_act_), model_.velocity().tail(n_act_),
                          joint_limits_, attractor_gains_);
  const auto offset = dynamics_.multibody_acceleration.tail(n_act_);
  qp.A = dynamics_.Q.bottomRows(n_act_);
  qp.a_lower = bounds.lower - offset;
  qp.a_upper = bounds.upper - offset;
  return qp;
}

}  // namespace footfall
