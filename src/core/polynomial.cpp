#include "polynomial.hpp"

#include <cmath>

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
