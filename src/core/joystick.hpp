// The virtual joystick's commanded path (thesis Sec. 6.8; footfall.running.Joystick): the
// speed, the path's position and its heading sampled on a uniform time grid, read between
// the samples as np.interp reads them (the same segment, the same formula: the same floats),
// and the footholds beside it.
#pragma once

#include "running_preview.hpp"

namespace footfall {

// The point `lateral_offset` [m] beside the path pose `pose` (x [m], y [m], heading [rad]) on
// the side `lateral_sign` (+1 left of travel), at the ground height `height` [m]: the
// joystick's foothold (Sec. 6.8), whatever path the pose comes from.
DesiredFoothold beside_path(const Vector3& pose, double lateral_offset, double lateral_sign,
                            double height);

class JoystickPath {
 public:
  // The grid [s] (increasing, ≥ 2 samples, spaced by `resolution` [s] up to rounding) and the
  // profiles sampled on it: x, y [m], heading [rad], speed [m/s].
  JoystickPath(Vector grid, double resolution, Vector x, Vector y, Vector heading, Vector speed);

  // (x [m], y [m], heading [rad]) at t [s]; before the grid its first sample, after it its
  // last, at NaN NaN.
  Vector3 pose(double t) const;
  double speed(double t) const;  // [m/s]

  // beside_path of the pose at t [s].
  DesiredFoothold foothold(double t, double lateral_offset, double lateral_sign,
                           double height) const;

  const Vector& grid() const { return grid_; }
  const Vector& x() const { return x_; }
  const Vector& y() const { return y_; }
  const Vector& heading() const { return heading_; }
  const Vector& speeds() const { return speed_; }

 private:
  Eigen::Index segment(double t) const;  // j with grid[j] ≤ t < grid[j + 1]; −1 before, n − 1 after
  double interpolate(const Vector& values, double t, Eigen::Index j) const;

  Vector grid_;
  double resolution_;
  Vector x_, y_, heading_, speed_;
};

// The footholds of a joystick on ground of one height: stance 0 on the side `first_sign`,
// then alternating.
struct JoystickFootholds {
  const JoystickPath* path;
  double lateral_offset, first_sign, height;

  DesiredFoothold operator()(int index, double time) const {
    const double sign = index % 2 == 0 ? first_sign : -first_sign;
    return path->foothold(time, lateral_offset, sign, height);
  }
};

}  // namespace footfall
