// Polynomials of boundary conditions (thesis Sec. 3.1): the time vectors of (3.1)–(3.3) and
// the evaluation of a polynomial in normalised time (footfall.math.Polynomial).
#pragma once

#include "types.hpp"

namespace footfall {

// t⁽ᵈ⁾(t): entry k is k!/(k−d)! t^(k−d) for k ≥ d, else 0 (3.1)–(3.2); order n + 1 entries.
Vector time_vector(double t, int order, int derivative);

// Row i is t⁽ᵈⁱ⁾(tᵢ)ᵀ: the time vectors of several instants and derivatives (3.3).
Matrix time_matrix(const Ref<Vector>& t, const Ref<Eigen::VectorXi>& derivatives, int order);

// The polynomial of order n = k − 1 meeting k boundary conditions f⁽ᵈⁱ⁾(tᵢ) = vᵢ (3.3)–(3.4),
// in the normalised time τ = (t − t₀)/s with t₀ and s the middle and half the span of the
// times (s = 1 for a single instant): P solves T_c P = F_c, row i of F_c being s^dᵢ vᵢ.
// ``values`` is k × m (a value of m entries per condition).
struct ConditionedPolynomial {
  Matrix coefficients;  // P, k × m, ascending powers of τ
  double offset, scale;
  // cond(T_c) in the 2-norm, ∞ for a singular T_c: the caller judges P by it
  // (footfall.math.Polynomial refuses above 1e10)
  double condition_number;
};
ConditionedPolynomial polynomial_through(const Ref<Vector>& times,
                                         const Ref<Eigen::VectorXi>& derivatives,
                                         const Ref<Matrix>& values);

// f⁽ᵈ⁾(tᵢ) (3.2) of the polynomial with coefficients P ((n + 1) × k, ascending powers) in the
// normalised time τ = (t − t₀)/s: row i is t⁽ᵈ⁾(τᵢ)ᵀ P / sᵈ.
Matrix polynomial_values(const Ref<Matrix>& coefficients, double offset, double scale,
                         const Ref<Vector>& t, int derivative);

// f, ḟ, f̈ at one time t as the rows of a 3 × k matrix (the same normalisation).
Matrix polynomial_sample(const Ref<Matrix>& coefficients, double offset, double scale, double t);

}  // namespace footfall
