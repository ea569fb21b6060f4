// Quaternion tracking control (thesis Sec. 3.4.3) on [η, ε] unit quaternions, and the
// quaternion of a rotation matrix: footfall.math's functions of the same names call these,
// and the whole-body QP's frame tasks run them in C++ (whole_body_qp.hpp).
#pragma once

#include <optional>

#include "types.hpp"

namespace footfall {

using Vector4 = Eigen::Vector4d;

// ζ_ref, ζ̇_ref, ζ̈_ref of one instant.
struct QuaternionReference {
  Vector4 zeta, zeta_dot, zeta_ddot;
};

// Gains of (3.31), (3.34): k_ζ,p [1/s²] and k_ζ,d [1/s], both positive.
struct QuaternionGains {
  double stiffness, damping;
};

// Z(a) b and Z(a)ᵀ b of (3.17): the products a ⊗ b and a⁻¹ ⊗ b (3.19).
Vector4 quaternion_product(const Vector4& a, const Vector4& b);
Vector4 quaternion_transposed_product(const Vector4& a, const Vector4& b);

// ω̇ = 4 (Eᵀ(ζ) ζ̈ + Eᵀ(ζ̇) ζ̇) (3.42) [rad/s²], world frame.
Vector3 angular_acceleration(const Vector4& zeta, const Vector4& zeta_dot,
                             const Vector4& zeta_ddot);

// Below this norm the direction of a non-unit quaternion, and so its projection onto the
// unit sphere, is lost (footfall.math.quaternion_spline's bound, and the swings').
inline constexpr double kMinProjectionNorm = 1e-3;

// A non-unit quaternion and its derivatives projected onto the unit sphere (3.26), (3.28)
// and ζ̈ with the tangential term (3.30) lacks (footfall.math.quaternion_spline); nullopt
// when ‖ζ_NU‖ is below ``min_norm``.
std::optional<QuaternionReference> project_to_unit_sphere(const Vector4& zeta_nu,
                                                          const Vector4& zeta_nu_dot,
                                                          const Vector4& zeta_nu_ddot,
                                                          double min_norm);

// The unit quaternion with η ≥ 0 of a rotation matrix: (3.22)–(3.23) where η is large,
// Shepperd's branches where it is small.
Vector4 quaternion_from_rotation(const Matrix3& R);

// ζ̈_des of the regulation law (3.31) with λ → 0 towards the fixed ζ_ref,c (the antipode
// closer to ζ).
Vector4 regulation_acceleration(const Vector4& zeta, const Vector4& zeta_dot,
                                const Vector4& zeta_ref_c, const QuaternionGains& gains);

// ζ̈_des tracking a reference (3.32)–(3.38).
Vector4 tracking_acceleration(const Vector4& zeta, const Vector4& zeta_dot,
                              const QuaternionReference& reference, const QuaternionGains& gains);

// ω̇_des [rad/s²] (world) tracking a reference: ζ̇ = E(ζ) ω (3.41), ζ̈_des by (3.32)–(3.38),
// ω̇_des by (3.42).
Vector3 angular_acceleration_command(const Vector4& zeta, const Vector3& omega,
                                     const QuaternionReference& reference,
                                     const QuaternionGains& gains);

}  // namespace footfall
