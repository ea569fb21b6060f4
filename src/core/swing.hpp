// Swing-foot references (thesis (4.14)–(4.17)), evaluated each tick: the sole's position
// from a horizontal quintic and a vertical polynomial, its orientation from a quaternion
// spline through two waypoints. footfall.whole_body.SwingTrajectory plans them (and re-plans
// them when the target moves); this evaluates one plan.
#pragma once

#include <optional>

#include "polynomial.hpp"
#include "wbc.hpp"

namespace footfall {

// A polynomial in the normalised time τ = (t − t₀)/s (footfall.math.Polynomial):
// coefficients (n + 1) × k in ascending powers, the offset t₀ [s] and the scale s [s].
struct TimedPolynomial {
  Matrix coefficients;
  double offset, scale;
};

// A quaternion spline through two waypoints (footfall.math.QuaternionSpline): the quintic
// blend (5.34)–(5.36) from ζ₀ to ζ₁ at ``t`` [s] after its start, projected onto the unit
// sphere (3.26)–(3.30); none where the blend's norm is below ``min_norm``.
std::optional<QuaternionReference> quaternion_blend(const Vector4& start, const Vector4& end,
                                                    double t, double duration, double min_norm);

class SwingCurve {
 public:
  // The x, y polynomial moves on [horizontal_start, horizontal_end] and the z polynomial on
  // [start, end]; before and after, each rests at its end, except that after ``end`` the
  // sole goes on down at ``touchdown_speed`` [m/s] (a runner's foot meets the ground when
  // the CoM does). The orientation is the quintic blend from ζ₀ to ζ₁ over
  // [orientation_start, orientation_end], projected onto the unit sphere (3.26)–(3.30).
  SwingCurve(TimedPolynomial horizontal, TimedPolynomial vertical, double start, double end,
             double horizontal_start, double horizontal_end, double orientation_start,
             double orientation_end, const Vector4& zeta_start, const Vector4& zeta_end,
             double touchdown_speed);

  // (4.15): the sole origin's position, velocity and acceleration [m, m/s, m/s²] and its
  // orientation with its rates at ``t`` [s].
  FrameTarget evaluate(double t) const;

 private:
  TimedPolynomial horizontal_, vertical_;
  double start_, end_, horizontal_start_, horizontal_end_, orientation_start_, orientation_end_;
  Vector4 zeta_start_, zeta_end_;
  double touchdown_speed_;
};

}  // namespace footfall
