// The virtual joystick's commanded path (joystick.hpp).
#include "joystick.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace footfall {

JoystickPath::JoystickPath(Vector grid, double resolution, Vector x, Vector y, Vector heading,
                           Vector speed)
    : grid_(std::move(grid)),
      resolution_(resolution),
      x_(std::move(x)),
      y_(std::move(y)),
      heading_(std::move(heading)),
      speed_(std::move(speed)) {
  const Eigen::Index n = grid_.size();
  if (n < 2 || !(resolution > 0.0)) throw InvalidInput("a joystick grid of >= 2 samples, spaced");
  if (x_.size() != n || y_.size() != n || heading_.size() != n || speed_.size() != n)
    throw InvalidInput("one x, y, heading and speed per grid sample");
  for (Eigen::Index i = 1; i < n; ++i)
    if (!(grid_[i] > grid_[i - 1])) throw InvalidInput("the joystick grid must increase");
}

Eigen::Index JoystickPath::segment(double t) const {
  const Eigen::Index n = grid_.size();
  if (!(t >= grid_[0])) return -1;
  if (t >= grid_[n - 1]) return n - 1;
  Eigen::Index j = std::min(static_cast<Eigen::Index>((t - grid_[0]) / resolution_), n - 2);
  while (grid_[j] > t) --j;  // the guess is off by rounding at most
  while (grid_[j + 1] <= t) ++j;
  return j;
}

double JoystickPath::interpolate(const Vector& values, double t, Eigen::Index j) const {
  if (std::isnan(t)) return t;  // as np.interp: no time, no value
  if (j < 0) return values[0];
  if (j >= values.size() - 1) return values[values.size() - 1];
  const double x0 = grid_[j], y0 = values[j];
  if (x0 == t) return y0;
  const double slope = (values[j + 1] - y0) / (grid_[j + 1] - x0);
  return slope * (t - x0) + y0;  // np.interp's
}

Vector3 JoystickPath::pose(double t) const {
  const Eigen::Index j = segment(t);
  return {interpolate(x_, t, j), interpolate(y_, t, j), interpolate(heading_, t, j)};
}

double JoystickPath::speed(double t) const { return interpolate(speed_, t, segment(t)); }

DesiredFoothold beside_path(const Vector3& pose, double lateral_offset, double lateral_sign,
                            double height) {
  const double offset = lateral_offset * lateral_sign;
  return {Vector3(pose[0] - offset * std::sin(pose[2]), pose[1] + offset * std::cos(pose[2]),
                  height),
          pose[2], lateral_sign};
}

DesiredFoothold JoystickPath::foothold(double t, double lateral_offset, double lateral_sign,
                                       double height) const {
  return beside_path(pose(t), lateral_offset, lateral_sign, height);
}

}  // namespace footfall
