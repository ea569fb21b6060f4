// The Eigen types of footfall._core, and the error it reports bad input with.
#pragma once

#include <Eigen/Dense>

#include <stdexcept>

namespace footfall {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector = Eigen::VectorXd;
using Matrix3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Vector3 = Eigen::Vector3d;

// Contiguous rows (or vectors), so that Eigen vectorises the products.
template <typename T>
using Ref = Eigen::Ref<const T>;

// Bad input to a formula; Python sees footfall.errors.InvalidInputError.
struct InvalidInput : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// A value that must be finite is not; Python sees footfall.errors.NonFiniteValueError.
struct NonFinite : InvalidInput {
  using InvalidInput::InvalidInput;
};

// A quaternion that must be of unit norm (3.15) is not; Python sees
// footfall.errors.NotUnitQuaternionError.
struct NotUnitQuaternion : InvalidInput {
  using InvalidInput::InvalidInput;
};

// The largest |‖ζ‖ − 1| accepted where (3.15) is required (footfall.math.UNIT_NORM_TOLERANCE).
inline constexpr double kUnitNormTolerance = 1e-6;

// A gait that cannot be planned; Python sees footfall.errors.InfeasibleGaitError.
struct InfeasibleGait : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace footfall
