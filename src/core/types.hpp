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

// A gait that cannot be planned; Python sees footfall.errors.InfeasibleGaitError.
struct InfeasibleGait : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace footfall
