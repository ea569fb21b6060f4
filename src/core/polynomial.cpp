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

Matrix polynomial_values(const Ref<Matrix>& coefficients, double offset, double scale,
                         const Ref<Vector>& t, int derivative) {
  if (!(scale > 0.0)) throw InvalidInput("a polynomial's time scale must be positive");
  const int order = static_cast<int>(coefficients.rows()) - 1;
  const double rate = std::pow(scale, derivative);  // d/dt = s⁻¹ d/dτ
  Matrix values(t.size(), coefficients.cols());
  for (Eigen::Index i = 0; i < t.size(); ++i)
    values.row(i) =
        time_vector((t[i] - offset) / scale, order, derivative).transpose() * coefficients / rate;
  return values;
}

Matrix polynomial_sample(const Ref<Matrix>& coefficients, double offset, double scale, double t) {
  if (!(scale > 0.0)) throw InvalidInput("a polynomial's time scale must be positive");
  const int order = static_cast<int>(coefficients.rows()) - 1;
  const double tau = (t - offset) / scale;
  Matrix rows(3, coefficients.cols());
  for (int d = 0; d < 3; ++d)
    rows.row(d) = time_vector(tau, order, d).transpose() * coefficients / std::pow(scale, d);
  return rows;
}

}  // namespace footfall
