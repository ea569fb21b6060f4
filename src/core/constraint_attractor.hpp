// Asymptotic constraint attractors (thesis Sec. 3.3): the acceleration bounds (3.9)–(3.12)
// that keep coordinates inside their position and velocity limits.
// footfall.math.constraint_attractor calls this, and the whole-body QP bounds its joint
// accelerations with it.
#pragma once

#include "types.hpp"

namespace footfall {

// Position and velocity limits of n coordinates; ±inf for none.
struct MotionLimits {
  Vector position_lower, position_upper, velocity_lower, velocity_upper;
};

// The attractors' gains: k_p = −λ₁λ₂ [1/s²], k_d = λ₁ + λ₂ [1/s] of (3.9) and λ_v [1/s] of
// (3.10).
struct AttractorGains {
  double k_p, k_d, velocity_pole;
};

struct AccelerationBounds {
  Vector lower, upper;
};

// (3.9)–(3.12), the velocity bounds clipped into the interval of the two position bounds
// (footfall.math.constraint_attractor explains why).
AccelerationBounds acceleration_bounds(const Ref<Vector>& position, const Ref<Vector>& velocity,
                                       const MotionLimits& limits, const AttractorGains& gains);

}  // namespace footfall
