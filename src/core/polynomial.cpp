#include "polynomial.hpp"

#include <Eigen/SVD>

#include <cmath>
#include <limits>

namespace footfall {

Vector time_vector(double t, int order, int derivative) {
  if (order < 0 || derivative < 0) throw InvalidInput("order and derivative must be >= 0");
  Vector row = Vector::Zero(order + 1);
  for (int k = derivative; k <= order; ++k) {
    double falling = 1.0;  // k!/(k−d)!
    for (int j = k - derivative + 1; j <= k; ++j) falling *= j;
    row[k] = falling * std::pow(t, static_cast<double>(k - derivative));
  }
  return row;
}

Matrix time_matrix(const Ref<Vector>& t, const Ref<Eigen::VectorXi>& derivatives, int order) {
  if (t.size() != derivatives.size()) throw InvalidInput("one derivative order per instant");
  Matrix rows(t.size(), order + 1);
  for (Eigen::Index i = 0; i < t.size(); ++i)
    rows.row(i) = time_vector(t[i], order, derivatives[i]).transpose();
  return rows;
}

ConditionedPolynomial polynomial_through(const Ref<Vector>& times,
                                         const Ref<Eigen::VectorXi>& derivatives,
                                         const Ref<Matrix>& values) {
  const Eigen::Index k = times.size();
  if (k == 0) throw InvalidInput("at least one boundary condition is needed");
  if (derivatives.size() != k || values.rows() != k)
    throw InvalidInput("one time, derivative order and value per boundary condition");
  if ((derivatives.array() < 0).any()) throw InvalidInput("derivative orders must be >= 0");
  if (!times.allFinite() || !values.allFinite())
    throw NonFinite("boundary condition times and values must be finite");
  ConditionedPolynomial p;
  const double first = times.minCoeff(), last = times.maxCoeff();
  p.offset = 0.5 * (first + last);
  const double half_span = 0.5 * (last - first);
  p.scale = half_span > 0.0 ? half_span : 1.0;
  const int order = static_cast<int>(k) - 1;
  const Vector tau = ((times.array() - p.offset) / p.scale).matrix();
  const Matrix T_c = time_matrix(tau, derivatives, order);  // (3.3)
  const Vector sigma = Eigen::JacobiSVD<Matrix>(T_c).singularValues();
  p.condition_number = sigma[k - 1] > 0.0 ? sigma[0] / sigma[k - 1]
                                         : std::numeric_limits<double>::infinity();
  Matrix F_c = values;  // a condition on the d-th derivative in t is s^d times that in τ
  for (Eigen::Index i = 0; i < k; ++i) F_c.row(i) *= std::pow(p.scale, derivatives[i]);
  p.coefficients = T_c.partialPivLu().solve(F_c);  // (3.4)
  return p;
}

namespace {

// The ``derivative``-th time derivative at the normalised time τ, t_d(τ)ᵀ P / s^d
// (d/dt = s⁻¹ d/dτ), of a polynomial whose time scale s was checked.
Eigen::RowVectorXd derivative_at(const Ref<Matrix>& coefficients, double scale, double tau,
                                 int derivative) {
  const int order = static_cast<int>(coefficients.rows()) - 1;
  return time_vector(tau, order, derivative).transpose() * coefficients /
         std::pow(scale, derivative);
}

void check_scale(double scale) {
  if (!(scale > 0.0)) throw InvalidInput("a polynomial's time scale must be positive");
}

}  // namespace

Matrix polynomial_values(const Ref<Matrix>& coefficients, double offset, double scale,
                         const Ref<Vector>& t, int derivative) {
  check_scale(scale);
  Matrix values(t.size(), coefficients.cols());
  for (Eigen::Index i = 0; i < t.size(); ++i)
    values.row(i) = derivative_at(coefficients, scale, (t[i] - offset) / scale, derivative);
  return values;
}

Matrix polynomial_sample(const Ref<Matrix>& coefficients, double offset, double scale, double t) {
  check_scale(scale);
  const double tau = (t - offset) / scale;
  Matrix rows(3, coefficients.cols());
  for (int d = 0; d < 3; ++d) rows.row(d) = derivative_at(coefficients, scale, tau, d);
  return rows;
}

}  // namespace footfall
