// The per-tick formulas of the whole-body controller (thesis chapter 4), on Eigen matrices.
//
// Pinocchio's results (M⁻¹, h, Jacobians, drifts, placements) come in as matrices; nothing
// here depends on Pinocchio. Python (footfall.wbc) calls these through footfall._core.
#pragma once

#include <optional>
#include <vector>

#include "quaternion.hpp"
#include "types.hpp"

namespace footfall {

// One sole in contact: its world placement, hybrid Jacobian and wrench basis in the sole frame.
struct SoleState {
  Matrix3 rotation;  // R, sole to world
  Vector3 origin;    // p [m], world
  Matrix jacobian;   // J (6 × nv), hybrid, linear rows first
  Matrix basis;      // B (6 × k): columns [u_i; c_i × u_i] in the sole frame
};

struct ContactMaps {
  Matrix generalized;                // Σ J_ciᵀ u_i (nv × n_ρ), (4.5)
  Matrix com_wrench;                 // ^comA_ρ (6 × n_ρ), (4.12)
  std::vector<Matrix> sole_wrenches; // per contact, B_w = diag(R, R) B (6 × k)
};

// (4.1)–(4.4), (4.12): the maps of the stacked force magnitudes ρ.
ContactMaps contact_maps(const std::vector<SoleState>& soles, const Vector3& com, Eigen::Index nv);

struct InputDynamics {
  Matrix Q;                        // M⁻¹ τA_u (nv × n_u), (4.7)
  Vector multibody_acceleration;   // q̈_MB = M⁻¹ (J_comᵀ F − h), (4.7)
};

// (4.5)–(4.7): q̈ = q̈_MB + Q u for u = [τ_act; ρ].
InputDynamics input_dynamics(const Ref<Matrix>& inverse_mass_matrix, const Ref<Vector>& nonlinear,
                             const Ref<Matrix>& generalized, const Ref<Matrix>& com_jacobian,
                             const std::optional<Vector3>& com_force);

struct TaskRows {
  Matrix D;
  Vector d;
  Vector weights;
};

// Row weights per unit of input change: w_i / max(‖D_i‖², 1e-12).
Vector input_change_weights(const Ref<Matrix>& D, const Ref<Vector>& weights);

// (4.21), (4.24): a_des = J q̈ + J̇v as D u = d with D = J Q, d = a_des − J̇v − J q̈_MB.
TaskRows acceleration_rows(const Ref<Matrix>& jacobian, const Ref<Vector>& drift,
                           const Ref<Vector>& desired, const Ref<Matrix>& Q,
                           const Ref<Vector>& multibody_acceleration, const Ref<Vector>& weights,
                           bool per_input_change);

// A frame task's reference at one instant (world): position [m], velocity [m/s] and
// acceleration [m/s²] of its origin (zeros where the reference has none), and orientation.
struct FrameTarget {
  Vector3 position, velocity, acceleration;
  QuaternionReference orientation;
};

// The PD gains k_p [1/s²], k_d [1/s] (both negative) of (4.16) and the quaternion gains.
struct FrameGains {
  double k_p, k_d;
  QuaternionGains quaternion;
};

// (4.16), (4.17)/(4.25): rows [first, first + count) of a frame's desired hybrid
// acceleration [m/s², rad/s²] (linear first), for its placement (R, p) and hybrid velocity;
// the rows are the pose (0, 6), the position (0, 3) or the orientation (3, 3).
Vector frame_task_acceleration(const Matrix3& rotation, const Vector3& position,
                               const Eigen::Matrix<double, 6, 1>& velocity, Eigen::Index first,
                               Eigen::Index count, const FrameTarget& target,
                               const FrameGains& gains);

// (4.26): q̈_act,des = k_p (q_act − q_act,ref) + k_d q̇_act (k_p, k_d negative).
Vector posture_acceleration(const Ref<Vector>& position, const Ref<Vector>& velocity,
                            const Ref<Vector>& reference, double k_p, double k_d);

// (4.10)–(4.11): [F_ext,des; τ_com,des] with τ_com,des = −k_h,l L, L = A_g,angular v.
Eigen::Matrix<double, 6, 1> com_wrench_target(const Vector3& force, const Ref<Matrix>& centroidal,
                                              const Ref<Vector>& velocity, double gain);

struct Objective {
  Matrix H;
  Vector f;
};

// min ½ uᵀHu − fᵀu  s.t.  lower ≤ u ≤ upper,  a_lower ≤ A u ≤ a_upper.
struct QpMatrices {
  Matrix H;
  Vector f, lower, upper;
  Matrix A;
  Vector a_lower, a_upper;
};

// The rows √W_i D_i and targets √W_i d_i of every task stacked, which assemble() forms H
// and f from (kept between ticks, so that their buffers are reused).
struct StackedRows {
  Matrix rows;
  Vector targets;
};

// (4.28)–(4.30): H = Σ D_iᵀ W_i D_i + W_reg, f = Σ D_iᵀ W_i d_i, written into H and f
// (whose buffers are reused where their sizes match) through ``stacked``.
void assemble(const std::vector<Ref<Matrix>>& maps, const std::vector<Ref<Vector>>& targets,
              const std::vector<Ref<Vector>>& weights, const Ref<Vector>& regularization,
              StackedRows& stacked, Matrix& H, Vector& f);
// The same, into new buffers.
Objective assemble(const std::vector<Ref<Matrix>>& maps, const std::vector<Ref<Vector>>& targets,
                   const std::vector<Ref<Vector>>& weights, const Ref<Vector>& regularization);

}  // namespace footfall
