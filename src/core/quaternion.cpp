// Quaternion tracking (quaternion.hpp), each product of (3.17) and (3.40) written out.
#include "quaternion.hpp"

#include <algorithm>
#include <cmath>

namespace footfall {

namespace {

// E(q) w of (3.40).
Vector4 e_product(const Vector4& q, const Vector3& w) {
  return {0.5 * (-q[1] * w[0] - q[2] * w[1] - q[3] * w[2]),
          0.5 * (q[0] * w[0] + q[3] * w[1] - q[2] * w[2]),
          0.5 * (-q[3] * w[0] + q[0] * w[1] + q[1] * w[2]),
          0.5 * (q[2] * w[0] - q[1] * w[1] + q[0] * w[2])};
}

// E(q)ᵀ x of (3.40).
Vector3 e_transposed_product(const Vector4& q, const Vector4& x) {
  return {0.5 * (-q[1] * x[0] + q[0] * x[1] - q[3] * x[2] + q[2] * x[3]),
          0.5 * (-q[2] * x[0] + q[3] * x[1] + q[0] * x[2] - q[1] * x[3]),
          0.5 * (-q[3] * x[0] - q[2] * x[1] + q[1] * x[2] + q[0] * x[3])};
}

double dot(const Vector4& a, const Vector4& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

}  // namespace

Vector4 quaternion_product(const Vector4& a, const Vector4& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[1] * b[0] + a[0] * b[1] - a[3] * b[2] + a[2] * b[3],
          a[2] * b[0] + a[3] * b[1] + a[0] * b[2] - a[1] * b[3],
          a[3] * b[0] - a[2] * b[1] + a[1] * b[2] + a[0] * b[3]};
}

Vector4 quaternion_transposed_product(const Vector4& a, const Vector4& b) {
  return {a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3],
          -a[1] * b[0] + a[0] * b[1] + a[3] * b[2] - a[2] * b[3],
          -a[2] * b[0] - a[3] * b[1] + a[0] * b[2] + a[1] * b[3],
          -a[3] * b[0] + a[2] * b[1] - a[1] * b[2] + a[0] * b[3]};
}

Vector3 angular_acceleration(const Vector4& zeta, const Vector4& zeta_dot,
                             const Vector4& zeta_ddot) {
  const Vector3 a = e_transposed_product(zeta, zeta_ddot), b = e_transposed_product(zeta_dot, zeta_dot);
  return {4.0 * (a[0] + b[0]), 4.0 * (a[1] + b[1]), 4.0 * (a[2] + b[2])};
}

std::optional<QuaternionReference> project_to_unit_sphere(const Vector4& zeta_nu,
                                                          const Vector4& zeta_nu_dot,
                                                          const Vector4& zeta_nu_ddot,
                                                          double min_norm) {
  const double norm = std::sqrt(dot(zeta_nu, zeta_nu));
  if (!(norm >= min_norm)) return std::nullopt;
  const Vector4 zeta = zeta_nu / norm;  // (3.26)
  const double radial = dot(zeta, zeta_nu_dot);
  const Vector4 zeta_dot = (zeta_nu_dot - radial * zeta) / norm;  // (3.28)
  const Vector4 tangent = (zeta_nu_ddot - dot(zeta, zeta_nu_ddot) * zeta) / norm;
  const Vector4 zeta_ddot =
      -dot(zeta_dot, zeta_dot) * zeta + tangent - (2.0 * radial / norm) * zeta_dot;
  return QuaternionReference{zeta, zeta_dot, zeta_ddot};
}

Vector4 quaternion_from_rotation(const Matrix3& R) {
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1),
               r12 = R(1, 2), r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const double trace = r00 + r11 + r22;
  if (trace >= std::max({r00, r11, r22})) {
    const double eta = 0.5 * std::sqrt(std::max(1.0 + trace, 0.0));  // (3.22)
    const double s = -0.25 / eta;
    return {eta, s * (r12 - r21), s * (r20 - r02), s * (r01 - r10)};  // (3.23)
  }
  Vector4 q;
  if (r00 >= r11 && r00 >= r22) {
    const double e = 0.5 * std::sqrt(std::max(1.0 + r00 - r11 - r22, 0.0));
    q = {(r21 - r12) / (4.0 * e), e, (r10 + r01) / (4.0 * e), (r20 + r02) / (4.0 * e)};
  } else if (r11 >= r22) {
    const double e = 0.5 * std::sqrt(std::max(1.0 + r11 - r22 - r00, 0.0));
    q = {(r02 - r20) / (4.0 * e), (r10 + r01) / (4.0 * e), e, (r21 + r12) / (4.0 * e)};
  } else {
    const double e = 0.5 * std::sqrt(std::max(1.0 + r22 - r00 - r11, 0.0));
    q = {(r10 - r01) / (4.0 * e), (r20 + r02) / (4.0 * e), (r21 + r12) / (4.0 * e), e};
  }
  return q[0] >= 0.0 ? q : Vector4(-q);
}

Vector4 regulation_acceleration(const Vector4& zeta, const Vector4& zeta_dot,
                                const Vector4& zeta_ref_c, const QuaternionGains& gains) {
  const double cos_arc = dot(zeta_ref_c, zeta);
  const double arc = std::acos(std::min(std::max(cos_arc, -1.0), 1.0));
  // l/sin l, by its Taylor series where the quotient loses precision.
  const double arc_over_sin = arc > 1e-4 ? arc / std::sin(arc) : 1.0 + arc * arc / 6.0;
  const double radial = -dot(zeta_dot, zeta_dot);
  const double k_p = gains.stiffness * arc_over_sin, k_d = gains.damping;
  // −ζ̇ᵀζ̇ ζ + k_p (l/sin l) (I − ζζᵀ) ζ_ref,c − k_d ζ̇, (I − ζζᵀ) ζ_ref,c = ζ_ref,c − cos l ζ
  Vector4 result;
  for (int i = 0; i < 4; ++i)
    result[i] = radial * zeta[i] + k_p * (zeta_ref_c[i] - cos_arc * zeta[i]) - k_d * zeta_dot[i];
  return result;
}

Vector4 tracking_acceleration(const Vector4& zeta, const Vector4& zeta_dot,
                              const QuaternionReference& reference, const QuaternionGains& gains) {
  Vector4 z = reference.zeta, z_dot = reference.zeta_dot, z_ddot = reference.zeta_ddot;
  if (dot(z, zeta) < 0.0) {  // (3.32)–(3.33): the closer antipode
    z = -z;
    z_dot = -z_dot;
    z_ddot = -z_ddot;
  }
  const Vector4 zeta_rel = quaternion_transposed_product(z, zeta);  // (3.35)
  const Vector4 zeta_rel_dot =
      quaternion_transposed_product(z_dot, zeta) + quaternion_transposed_product(z, zeta_dot);  // (3.36)
  const Vector4 desired =
      regulation_acceleration(zeta_rel, zeta_rel_dot, Vector4(1.0, 0.0, 0.0, 0.0), gains);  // (3.34)
  const Vector4 c = quaternion_transposed_product(z_ddot, zeta), d = quaternion_transposed_product(z_dot, zeta_dot);
  Vector4 e;
  for (int i = 0; i < 4; ++i) e[i] = desired[i] - c[i] - 2.0 * d[i];
  return quaternion_product(z, e);  // (3.38)
}

Vector3 angular_acceleration_command(const Vector4& zeta, const Vector3& omega,
                                     const QuaternionReference& reference,
                                     const QuaternionGains& gains) {
  const Vector4 zeta_dot = e_product(zeta, omega);  // (3.41)
  return angular_acceleration(zeta, zeta_dot,
                              tracking_acceleration(zeta, zeta_dot, reference, gains));  // (3.42)
}

}  // namespace footfall
