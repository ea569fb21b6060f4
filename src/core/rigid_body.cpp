// Pinocchio's algorithms of one control tick (rigid_body.hpp).
#include "rigid_body.hpp"

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/compute-all-terms.hpp>
#include <pinocchio/algorithm/frames.hpp>

#include <string>

namespace footfall {

struct RigidBodyDynamics::Pinocchio {
  pinocchio::Model model;
  pinocchio::Data data;
};

namespace {

pinocchio::JointModel joint_model(const JointSpec& joint) {
  const std::string& type = joint.type;
  if (type == "JointModelFreeFlyer") return pinocchio::JointModelFreeFlyer();
  if (type == "JointModelRX") return pinocchio::JointModelRX();
  if (type == "JointModelRY") return pinocchio::JointModelRY();
  if (type == "JointModelRZ") return pinocchio::JointModelRZ();
  if (type == "JointModelRevoluteUnaligned")
    return pinocchio::JointModelRevoluteUnaligned(joint.axis);
  if (type == "JointModelRUBX") return pinocchio::JointModelRUBX();
  if (type == "JointModelRUBY") return pinocchio::JointModelRUBY();
  if (type == "JointModelRUBZ") return pinocchio::JointModelRUBZ();
  if (type == "JointModelRevoluteUnboundedUnaligned")
    return pinocchio::JointModelRevoluteUnboundedUnaligned(joint.axis);
  if (type == "JointModelPX") return pinocchio::JointModelPX();
  if (type == "JointModelPY") return pinocchio::JointModelPY();
  if (type == "JointModelPZ") return pinocchio::JointModelPZ();
  if (type == "JointModelPrismaticUnaligned")
    return pinocchio::JointModelPrismaticUnaligned(joint.axis);
  throw InvalidInput("joint " + joint.name + " is a " + type +
                     ", which the compiled model does not take (free-flyer, revolute and "
                     "prismatic joints only)");
}

pinocchio::SE3 placement(const Matrix3& rotation, const Vector3& translation) {
  return pinocchio::SE3(Eigen::Matrix3d(rotation), translation);
}

}  // namespace

RigidBodyDynamics::RigidBodyDynamics(const std::vector<JointSpec>& joints,
                                     const std::vector<FrameSpec>& frames,
                                     const Vector& armature)
    : pinocchio_(std::make_unique<Pinocchio>()) {
  pinocchio::Model& model = pinocchio_->model;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const JointSpec& joint = joints[i];
    if (joint.parent < 0 || static_cast<std::size_t>(joint.parent) > i)
      throw InvalidInput("joint " + joint.name + " comes before its parent");
    const auto index = model.addJoint(static_cast<pinocchio::JointIndex>(joint.parent),
                                      joint_model(joint),
                                      placement(joint.rotation, joint.translation), joint.name);
    model.appendBodyToJoint(
        index, pinocchio::Inertia(joint.mass, joint.lever, Eigen::Matrix3d(joint.inertia)),
        pinocchio::SE3::Identity());
  }
  for (const FrameSpec& frame : frames) {
    if (frame.parent_joint < 0 || frame.parent_joint >= model.njoints || frame.parent_frame < 0 ||
        frame.parent_frame >= static_cast<int>(model.nframes))
      throw InvalidInput("frame " + frame.name + " names a joint or frame not yet added");
    // Without its inertia: the joints' inertias above already hold every body.
    model.addFrame(pinocchio::Frame(frame.name, static_cast<pinocchio::JointIndex>(frame.parent_joint),
                                    static_cast<pinocchio::FrameIndex>(frame.parent_frame),
                                    placement(frame.rotation, frame.translation),
                                    static_cast<pinocchio::FrameType>(frame.type)),
                   false);
  }
  if (armature.size() != model.nv) throw InvalidInput("one armature value per velocity");
  model.armature = armature;
  pinocchio_->data = pinocchio::Data(model);
  const Eigen::Index nv = model.nv;
  mass_matrix_.setZero(nv, nv);
  inverse_mass_matrix_.setZero(nv, nv);
  com_jacobian_.setZero(3, nv);
  centroidal_.setZero(6, nv);
  nonlinear_.setZero(nv);
  configuration_.setZero(model.nq);
  velocity_.setZero(nv);
  com_.setZero();
  com_velocity_.setZero();
  centroidal_drift_.setZero();
  jacobians_.assign(model.nframes, Matrix::Zero(6, nv));
  drifts_.assign(model.nframes, Eigen::Matrix<double, 6, 1>::Zero());
  jacobian_current_.assign(model.nframes, 0);
  drift_current_.assign(model.nframes, 0);
}

RigidBodyDynamics::~RigidBodyDynamics() = default;

Eigen::Index RigidBodyDynamics::nq() const { return pinocchio_->model.nq; }
Eigen::Index RigidBodyDynamics::nv() const { return pinocchio_->model.nv; }
Eigen::Index RigidBodyDynamics::nframes() const { return pinocchio_->model.nframes; }

void RigidBodyDynamics::update(const Ref<Vector>& q, const Ref<Vector>& v) {
  const pinocchio::Model& model = pinocchio_->model;
  pinocchio::Data& data = pinocchio_->data;
  if (q.size() != model.nq || v.size() != model.nv)
    throw InvalidInput("q or v of the wrong size for this model");
  configuration_ = q;
  velocity_ = v;
  pinocchio::computeAllTerms(model, data, q, v);
  pinocchio::computeMinverse(model, data, q);
  pinocchio::updateFramePlacements(model, data);
  // The algorithms fill the upper triangles of M and M⁻¹.
  mass_matrix_ = data.M;
  mass_matrix_.triangularView<Eigen::StrictlyLower>() = mass_matrix_.transpose();
  inverse_mass_matrix_ = data.Minv;
  inverse_mass_matrix_.triangularView<Eigen::StrictlyLower>() = inverse_mass_matrix_.transpose();
  nonlinear_ = data.nle;
  com_ = data.com[0];
  com_velocity_ = data.vcom[0];
  com_jacobian_ = data.Jcom;
  centroidal_ = data.Ag;
  centroidal_drift_.noalias() = data.dAg * v;
  std::fill(jacobian_current_.begin(), jacobian_current_.end(), 0);
  std::fill(drift_current_.begin(), drift_current_.end(), 0);
}

void RigidBodyDynamics::check_frame(Eigen::Index frame) const {
  if (frame < 0 || frame >= nframes()) throw InvalidInput("no frame " + std::to_string(frame));
}

Matrix3 RigidBodyDynamics::frame_rotation(Eigen::Index frame) const {
  check_frame(frame);
  return pinocchio_->data.oMf[static_cast<std::size_t>(frame)].rotation();
}

Vector3 RigidBodyDynamics::frame_translation(Eigen::Index frame) const {
  check_frame(frame);
  return pinocchio_->data.oMf[static_cast<std::size_t>(frame)].translation();
}

const Matrix& RigidBodyDynamics::frame_jacobian(Eigen::Index frame) {
  check_frame(frame);
  const auto i = static_cast<std::size_t>(frame);
  if (!jacobian_current_[i]) {
    // Only the columns of the joints that support the frame are written: zero the rest.
    Matrix& jacobian = jacobians_[i];
    jacobian.setZero(6, nv());
    pinocchio::getFrameJacobian(pinocchio_->model, pinocchio_->data,
                                static_cast<pinocchio::FrameIndex>(frame),
                                pinocchio::LOCAL_WORLD_ALIGNED, jacobian);
    jacobian_current_[i] = 1;
  }
  return jacobians_[i];
}

const Eigen::Matrix<double, 6, 1>& RigidBodyDynamics::frame_drift(Eigen::Index frame) {
  check_frame(frame);
  const auto i = static_cast<std::size_t>(frame);
  if (!drift_current_[i]) {
    drifts_[i] = pinocchio::getFrameClassicalAcceleration(
                     pinocchio_->model, pinocchio_->data,
                     static_cast<pinocchio::FrameIndex>(frame), pinocchio::LOCAL_WORLD_ALIGNED)
                     .toVector();
    drift_current_[i] = 1;
  }
  return drifts_[i];
}

}  // namespace footfall
