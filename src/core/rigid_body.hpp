// The controller's rigid-body model in C++: Pinocchio's algorithms of one control tick.
//
// The model is rebuilt joint by joint from the one Python loaded (footfall.robot.model):
// the same joints, placements, inertias, armature and frames, so frame ids agree. Nothing
// of the Pinocchio library is linked: its algorithms are templates, compiled here from the
// headers of the `pin` wheel, for this module's instruction set.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "types.hpp"

namespace footfall {

// One joint of the tree, as Pinocchio's Python model gives it.
struct JointSpec {
  std::string name;
  std::string type;  // Pinocchio's short name: JointModelFreeFlyer, JointModelRX, ...
  Vector3 axis;      // of the unaligned revolute and prismatic joints
  int parent;        // joint index; 0: the universe
  Matrix3 rotation;  // placement in the parent joint's frame
  Vector3 translation;
  double mass;           // of the bodies it carries [kg]
  Vector3 lever;         // their CoM in the joint frame [m]
  Matrix3 inertia;       // about that CoM [kg m²]
};

// One frame (frame 0, the universe, is implicit).
struct FrameSpec {
  std::string name;
  int parent_joint;
  int parent_frame;
  Matrix3 rotation;  // placement in the parent joint's frame
  Vector3 translation;
  int type;  // Pinocchio's FrameType value
};

// What one update leaves: (4.5)'s M and h with M⁻¹, the CoM and centroidal quantities, frame
// placements; frame Jacobians and drifts are computed on first use after each update.
class RigidBodyDynamics {
 public:
  RigidBodyDynamics(const std::vector<JointSpec>& joints, const std::vector<FrameSpec>& frames,
                    const Vector& armature);
  ~RigidBodyDynamics();
  RigidBodyDynamics(const RigidBodyDynamics&) = delete;
  RigidBodyDynamics& operator=(const RigidBodyDynamics&) = delete;

  Eigen::Index nq() const;
  Eigen::Index nv() const;
  Eigen::Index nframes() const;

  // computeAllTerms (kinematics at zero acceleration, Jacobians, M, h, CoM, A_g and Ȧ_g),
  // computeMinverse, frame placements. M and M⁻¹ are symmetrised.
  void update(const Ref<Vector>& q, const Ref<Vector>& v);

  const Vector& configuration() const { return configuration_; }  // q of the last update
  const Vector& velocity() const { return velocity_; }            // v of the last update
  const Matrix& mass_matrix() const { return mass_matrix_; }
  const Matrix& inverse_mass_matrix() const { return inverse_mass_matrix_; }
  const Vector& nonlinear_effects() const { return nonlinear_; }
  const Vector3& com() const { return com_; }
  const Vector3& com_velocity() const { return com_velocity_; }
  const Matrix& com_jacobian() const { return com_jacobian_; }
  const Matrix& centroidal_matrix() const { return centroidal_; }  // A_g (6 × nv)
  const Eigen::Matrix<double, 6, 1>& centroidal_drift() const { return centroidal_drift_; }

  // World placement of a frame: rotation (frame to world) and origin [m].
  Matrix3 frame_rotation(Eigen::Index frame) const;
  Vector3 frame_translation(Eigen::Index frame) const;
  // Hybrid (LOCAL_WORLD_ALIGNED) Jacobian, linear rows first (6 × nv), and the frame's
  // classical acceleration at q̈ = 0 (J̇v with the centripetal ω × ṗ), both cached per update.
  const Matrix& frame_jacobian(Eigen::Index frame);
  const Eigen::Matrix<double, 6, 1>& frame_drift(Eigen::Index frame);

 private:
  void check_frame(Eigen::Index frame) const;

  struct Pinocchio;  // Pinocchio's model and data, kept out of this header
  std::unique_ptr<Pinocchio> pinocchio_;
  Matrix mass_matrix_, inverse_mass_matrix_, com_jacobian_, centroidal_;
  Vector nonlinear_;
  Vector3 com_, com_velocity_;
  Eigen::Matrix<double, 6, 1> centroidal_drift_;
  Vector configuration_, velocity_;
  std::vector<Matrix> jacobians_;
  std::vector<Eigen::Matrix<double, 6, 1>> drifts_;
  std::vector<char> jacobian_current_, drift_current_;
};

}  // namespace footfall
