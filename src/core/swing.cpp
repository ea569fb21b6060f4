#include "swing.hpp"

#include <algorithm>
#include <utility>

#include "walking.hpp"  // quintic_blend_weights

namespace footfall {

std::optional<QuaternionReference> quaternion_blend(const Vector4& start, const Vector4& end,
                                                    double t, double duration, double min_norm) {
  const BlendWeights w = quintic_blend_weights(t, duration);
  const Vector4 step = end - start;
  return project_to_unit_sphere(start + w.w * step, w.w_dot * step, w.w_ddot * step, min_norm);
}

SwingCurve::SwingCurve(TimedPolynomial horizontal, TimedPolynomial vertical, double start,
                       double end, double horizontal_start, double horizontal_end,
                       double orientation_start, double orientation_end,
                       const Vector4& zeta_start, const Vector4& zeta_end,
                       double touchdown_speed)
    : horizontal_(std::move(horizontal)),
      vertical_(std::move(vertical)),
      start_(start),
      end_(end),
      horizontal_start_(horizontal_start),
      horizontal_end_(horizontal_end),
      orientation_start_(orientation_start),
      orientation_end_(orientation_end),
      zeta_start_(zeta_start),
      zeta_end_(zeta_end),
      touchdown_speed_(touchdown_speed) {
  if (horizontal_.coefficients.cols() != 2 || vertical_.coefficients.cols() != 1)
    throw InvalidInput("a swing needs an x, y polynomial and a z polynomial");
  if (!(start_ < end_ && horizontal_start_ <= horizontal_end_ &&
        orientation_start_ < orientation_end_ && touchdown_speed_ >= 0.0))
    throw InvalidInput("a swing's times must increase and its touch-down speed be >= 0");
}

FrameTarget SwingCurve::evaluate(double t) const {
  const double tz = std::clamp(t, start_, end_);
  const Matrix xy = polynomial_sample(horizontal_.coefficients, horizontal_.offset,
                                      horizontal_.scale,
                                      std::clamp(t, horizontal_start_, horizontal_end_));
  const Matrix z = polynomial_sample(vertical_.coefficients, vertical_.offset, vertical_.scale, tz);
  const bool moving = horizontal_start_ <= t && t <= horizontal_end_;
  const bool swinging = start_ <= t && t <= end_;
  Vector3 rows[3];
  for (int d = 0; d < 3; ++d)
    rows[d] << (d == 0 || moving ? xy(d, 0) : 0.0), (d == 0 || moving ? xy(d, 1) : 0.0),
        (d == 0 || swinging ? z(d, 0) : 0.0);
  if (t > end_ && touchdown_speed_ > 0.0) {  // on down to the ground
    rows[0][2] -= touchdown_speed_ * (t - end_);
    rows[1][2] = -touchdown_speed_;
    rows[2][2] = 0.0;
  }
  const double since = std::clamp(tz, orientation_start_, orientation_end_) - orientation_start_;
  const auto orientation = quaternion_blend(zeta_start_, zeta_end_, since,
                                            orientation_end_ - orientation_start_,
                                            kMinProjectionNorm);
  if (!orientation) throw InvalidInput("a swing's orientation passes too close to zero");
  return {rows[0], rows[1], rows[2], *orientation};
}

}  // namespace footfall
