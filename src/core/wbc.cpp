#include "wbc.hpp"

namespace footfall {

namespace {

Matrix3 skew(const Vector3& x) {
  Matrix3 s;
  s << 0.0, -x.z(), x.y(), x.z(), 0.0, -x.x(), -x.y(), x.x(), 0.0;
  return s;
}

}  // namespace

ContactMaps contact_maps(const std::vector<SoleState>& soles, const Vector3& com, Eigen::Index nv) {
  Eigen::Index n_rho = 0;
  for (const SoleState& sole : soles) n_rho += sole.basis.cols();
  ContactMaps maps{Matrix(nv, n_rho), Matrix(6, n_rho), {}};
  maps.sole_wrenches.reserve(soles.size());
  Eigen::Index start = 0;
  for (const SoleState& sole : soles) {
    const Eigen::Index k = sole.basis.cols();
    Matrix world(6, k);  // B_w = diag(R, R) B
    world.topRows<3>().noalias() = sole.rotation * sole.basis.topRows<3>();
    world.bottomRows<3>().noalias() = sole.rotation * sole.basis.bottomRows<3>();
    // A force u at p + R c does the virtual work of the wrench [u; R c × u] at p.
    maps.generalized.middleCols(start, k).noalias() = sole.jacobian.transpose() * world;
    // (4.4): moments about the CoM, shifted from the sole origin by (p − x_com) × u.
    auto about_com = maps.com_wrench.middleCols(start, k);
    about_com = world;
    about_com.bottomRows<3>().noalias() += skew(sole.origin - com) * world.topRows<3>();
    maps.sole_wrenches.push_back(std::move(world));
    start += k;
  }
  return maps;
}

InputDynamics input_dynamics(const Ref<Matrix>& inverse_mass_matrix, const Ref<Vector>& nonlinear,
                             const Ref<Matrix>& generalized, const Ref<Matrix>& com_jacobian,
                             const std::optional<Vector3>& com_force) {
  const Eigen::Index nv = inverse_mass_matrix.rows(), n_act = nv - 6, n_rho = generalized.cols();
  InputDynamics dynamics{Matrix(nv, n_act + n_rho), Vector(nv)};
  // τA_u = [S_act, Σ J_ciᵀ u_i]: the torque columns of Q are M⁻¹'s joint columns.
  dynamics.Q.leftCols(n_act) = inverse_mass_matrix.rightCols(n_act);
  dynamics.Q.rightCols(n_rho).noalias() = inverse_mass_matrix * generalized;
  Vector force = -nonlinear;
  if (com_force) force.noalias() += com_jacobian.transpose() * *com_force;
  dynamics.multibody_acceleration.noalias() = inverse_mass_matrix * force;
  return dynamics;
}

Vector input_change_weights(const Ref<Matrix>& D, const Ref<Vector>& weights) {
  return weights.cwiseQuotient(D.rowwise().squaredNorm().cwiseMax(1e-12));
}

TaskRows acceleration_rows(const Ref<Matrix>& jacobian, const Ref<Vector>& drift,
                           const Ref<Vector>& desired, const Ref<Matrix>& Q,
                           const Ref<Vector>& multibody_acceleration, const Ref<Vector>& weights,
                           bool per_input_change) {
  TaskRows rows{jacobian * Q, desired - drift - jacobian * multibody_acceleration, weights};
  if (per_input_change) rows.weights = input_change_weights(rows.D, weights);
  return rows;
}

Vector frame_task_acceleration(const Matrix3& rotation, const Vector3& position,
                               const Eigen::Matrix<double, 6, 1>& velocity, Eigen::Index first,
                               Eigen::Index count, const FrameTarget& target,
                               const FrameGains& gains) {
  const bool linear = first == 0, angular = first + count == 6;
  if (!((first == 0 || first == 3) && (count == 3 || count == 6) && first + count <= 6))
    throw InvalidInput("a frame task controls the pose, the position or the orientation");
  Vector desired(count);
  if (linear)  // (4.16): ẍ_ref + k_p (x − x_ref) + k_d (ẋ − ẋ_ref)
    for (int i = 0; i < 3; ++i)
      desired[i] = target.acceleration[i] + gains.k_p * (position[i] - target.position[i]) +
                   gains.k_d * (velocity[i] - target.velocity[i]);
  if (angular)  // (4.17), (4.25)
    desired.tail<3>() = angular_acceleration_command(quaternion_from_rotation(rotation),
                                                     velocity.tail<3>(), target.orientation,
                                                     gains.quaternion);
  return desired;
}

Vector posture_acceleration(const Ref<Vector>& position, const Ref<Vector>& velocity,
                            const Ref<Vector>& reference, double k_p, double k_d) {
  if (velocity.size() != position.size() || reference.size() != position.size())
    throw InvalidInput("one position, velocity and reference per joint");
  return k_p * (position - reference) + k_d * velocity;
}

Eigen::Matrix<double, 6, 1> com_wrench_target(const Vector3& force, const Ref<Matrix>& centroidal,
                                              const Ref<Vector>& velocity, double gain) {
  if (centroidal.rows() != 6 || centroidal.cols() != velocity.size())
    throw InvalidInput("A_g must be 6 × nv");
  Eigen::Matrix<double, 6, 1> target;
  target << force, -gain * (centroidal.bottomRows<3>() * velocity);
  return target;
}

void assemble(const std::vector<Ref<Matrix>>& maps, const std::vector<Ref<Vector>>& targets,
              const std::vector<Ref<Vector>>& weights, const Ref<Vector>& regularization,
              StackedRows& stacked, Matrix& H, Vector& f) {
  const Eigen::Index n = regularization.size();
  Eigen::Index total = 0;
  for (const auto& D : maps) total += D.rows();
  // The rows √W_i D_i and targets √W_i d_i stacked as S and s: H = SᵀS + W_reg is one
  // symmetric rank-k update (half the products of summing D_iᵀ W_i D_i), f = Sᵀs.
  Matrix& scaled = stacked.rows;
  scaled.resize(total, n);
  stacked.targets.resize(total);
  Eigen::Index row = 0;
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const Eigen::Index k = maps[i].rows();
    if ((weights[i].array() < 0.0).any()) throw InvalidInput("task weights must be >= 0");
    const Vector root = weights[i].cwiseSqrt();
    scaled.middleRows(row, k).noalias() = root.asDiagonal() * maps[i];
    stacked.targets.segment(row, k) = root.cwiseProduct(targets[i]);
    row += k;
  }
  H.setZero(n, n);
  H.diagonal() = regularization;  // (4.28): W_reg on the diagonal
  H.selfadjointView<Eigen::Lower>().rankUpdate(scaled.transpose());
  H.triangularView<Eigen::StrictlyUpper>() = H.transpose();
  f.resize(n);
  f.noalias() = scaled.transpose() * stacked.targets;
}

Objective assemble(const std::vector<Ref<Matrix>>& maps, const std::vector<Ref<Vector>>& targets,
                   const std::vector<Ref<Vector>>& weights, const Ref<Vector>& regularization) {
  StackedRows stacked;
  Objective objective;
  assemble(maps, targets, weights, regularization, stacked, objective.H, objective.f);
  return objective;
}

}  // namespace footfall
