// The constraint attractors' acceleration bounds (constraint_attractor.hpp).
#include "constraint_attractor.hpp"

#include <algorithm>

namespace footfall {

AccelerationBounds acceleration_bounds(const Ref<Vector>& position, const Ref<Vector>& velocity,
                                       const MotionLimits& limits, const AttractorGains& gains) {
  const Eigen::Index n = limits.position_lower.size();
  if (position.size() != n || velocity.size() != n || limits.position_upper.size() != n ||
      limits.velocity_lower.size() != n || limits.velocity_upper.size() != n)
    throw InvalidInput("one position, velocity and four limits per coordinate");
  AccelerationBounds bounds{Vector(n), Vector(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const double q = position[i], qd = velocity[i];
    const double position_lower = gains.k_p * (q - limits.position_lower[i]) + gains.k_d * qd;  // (3.9)
    const double position_upper = gains.k_p * (q - limits.position_upper[i]) + gains.k_d * qd;
    const double velocity_lower = gains.velocity_pole * (qd - limits.velocity_lower[i]);  // (3.10)
    const double velocity_upper = gains.velocity_pole * (qd - limits.velocity_upper[i]);
    // (3.11)–(3.12)
    bounds.lower[i] = std::min(std::max(velocity_lower, position_lower), position_upper);
    bounds.upper[i] = std::min(std::max(velocity_upper, position_lower), position_upper);
  }
  return bounds;
}

}  // namespace footfall
