#include "walking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace footfall {

BlendWeights quintic_blend_weights(double t, double duration) {
  const double tau = std::min(std::max(t / duration, 0.0), 1.0);
  const double tau2 = tau * tau;
  return {
      tau2 * tau * (10.0 - 15.0 * tau + 6.0 * tau2),                      // (5.34)
      30.0 * tau2 * (1.0 - tau) * (1.0 - tau) / duration,                  // (5.35)
      60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2) / (duration * duration),  // (5.36)
  };
}

Matrix quintic_blend_weight_rows(const Ref<Vector>& t, double duration) {
  Matrix rows(t.size(), 3);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const BlendWeights w = quintic_blend_weights(t[i], duration);
    rows.row(i) << w.w, w.w_dot, w.w_ddot;
  }
  return rows;
}

PhaseShape phase_shape(double t, double T, double b) {
  const double eps = std::exp((t - T) / b);
  const double b2 = b * b, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  const double gamma = 1.0 - 6.0 * b / T + 12.0 * b2 / T2;
  const double s = (60.0 * b2 * gamma * (t + b - eps * (T + b)) +
                    30.0 * b * gamma * (t2 - eps * T2) + 10.0 * gamma * (t3 - eps * T3) +
                    (-15.0 / T + 30.0 * b / T2) * (t4 - eps * T4) + 6.0 / T2 * (t5 - eps * T5)) /
                   T3;
  return {eps, s};
}

DcmPoint dcm_reference(const DcmPhase& phase, double t, double b, double dz_vrp) {
  const double t1 = std::min(std::max(t - phase.start_time, 0.0), phase.duration);
  const PhaseShape shape = phase_shape(t1, phase.duration, b);
  DcmPoint point;
  point.time_in_phase = t1;
  point.dcm = phase.vrp_start + shape.eps * phase.to_final_dcm + shape.s * phase.vrp_change;
  const double weight = quintic_blend_weights(t1, phase.duration).w;
  point.ecmp = phase.ecmp_start + weight * phase.ecmp_change;  // (5.34)
  point.vrp = point.ecmp + Vector3(0.0, 0.0, dz_vrp) +
              (1.0 - weight) * phase.start_height_change;  // (5.38), blended as the eCMP
  point.dcm_velocity = (point.dcm - point.vrp) / b;        // (5.45)
  return point;
}

Vector3 lean_shift(const Vector3& force_estimate, double b, double mass) {
  Vector3 shift = -(b * b / mass) * force_estimate;
  shift.z() = 0.0;
  return shift;
}

DcmTracking dcm_track(const DcmLaw& law, const Vector3& x, const Vector3& dcm,
                      const Vector3& vrp_ref, const Vector3& dcm_ref,
                      const Vector3& force_estimate) {
  const double b2 = law.b * law.b;
  DcmTracking out;
  out.lean = lean_shift(force_estimate, law.b, law.mass);  // (5.78)–(5.79)
  out.vrp = vrp_ref + out.lean;
  if (law.r1 != 0.0) out.vrp += law.r1 * (x - dcm);
  out.vrp += law.r2 * (dcm - (dcm_ref + out.lean));                                // (5.47)
  out.external_force = law.mass / b2 * (x - out.vrp) - law.weight - force_estimate;  // (5.86)
  out.ecmp = x - b2 / law.mass * out.external_force;
  return out;
}

DisturbanceObserver::DisturbanceObserver(double mass, double gain,
                                         const Vector3& initial_velocity, double force_limit)
    : mass_(mass), gain_(gain), force_limit_(force_limit), momentum_(mass * initial_velocity) {
  if (!(std::isfinite(gain) && gain > 0.0))
    throw InvalidInput("observer gain k_F must be positive");
  if (!(force_limit > 0.0)) throw InvalidInput("force_limit must be positive");
}

const Vector3& DisturbanceObserver::estimate_from(const Vector3& velocity) {
  const Vector3 momentum = mass_ * velocity;
  estimate_ = gain_ * (momentum - momentum_);  // (5.75)
  if (force_limit_ < std::numeric_limits<double>::infinity()) {
    const double norm = std::sqrt(estimate_.dot(estimate_));
    if (norm > force_limit_) {
      estimate_ *= force_limit_ / norm;
      momentum_ = momentum - estimate_ / gain_;  // anti-windup
    }
  }
  return estimate_;
}

void DisturbanceObserver::advance(const Vector3& known_force, double dt) {
  momentum_ = momentum_ + (known_force + estimate_) * dt;  // (5.76)
}

WalkerTick::WalkerTick(const DcmLaw& law, double dz_vrp, bool leaning,
                       const DisturbanceObserver& observer, double adjustment_period,
                       bool keep_snapshots)
    : law_(law),
      dz_vrp_(dz_vrp),
      leaning_(leaning),
      observer_(observer),
      adjustment_period_(adjustment_period),
      keep_snapshots_(keep_snapshots),
      next_placement_(std::numeric_limits<double>::infinity()),
      next_adjustment_(-std::numeric_limits<double>::infinity()),
      last_force_(-law.weight) {}

void WalkerTick::set_phase(const DcmPhase& phase, double valid_from, double valid_until) {
  phase_ = phase;
  valid_from_ = valid_from;
  valid_until_ = valid_until;
}

void WalkerTick::restart_adjustments() {
  next_adjustment_ = -std::numeric_limits<double>::infinity();
  snapshot_.reset();
}

bool WalkerTick::event_due(double t, const Vector3&, const Vector3&) const {
  // The placement tolerance is WalkingController's: a touch-down time within 1 ns counts.
  return !phase_ || t < valid_from_ || t >= valid_until_ || next_placement_ <= t + 1e-9;
}

Vector3 WalkerTick::tick(double t, const Vector3& x, const Vector3& velocity,
                         const Vector3& applied, double* diagnostics) {
  if (!phase_) throw InvalidInput("the walker's tick has no phase");
  if (last_time_) observer_.advance(applied + law_.weight, t - *last_time_);
  const Vector3 force_estimate = observer_.estimate_from(velocity);
  const DcmPoint reference = dcm_reference(*phase_, t, law_.b, dz_vrp_);
  const Vector3 dcm = x + law_.b * velocity;  // (5.20)
  const Vector3 leaned = leaning_ ? force_estimate : Vector3::Zero();
  const DcmTracking command = dcm_track(law_, x, dcm, reference.vrp, reference.dcm, leaned);
  adjustment_due_ = adjusting_ && t >= next_adjustment_;
  if (adjustment_due_) {
    if (keep_snapshots_) snapshot_ = WalkerSnapshot{t, x, velocity, force_estimate};
    next_adjustment_ = t + adjustment_period_;
  }
  last_time_ = t;
  last_force_ = command.external_force;
  if (diagnostics) {
    Eigen::Map<Eigen::Matrix<double, walker_diagnostic_rows, 3, Eigen::RowMajor>> rows(diagnostics);
    rows.row(0) = dcm;
    rows.row(1) = reference.dcm;
    rows.row(2) = reference.dcm + command.lean;  // the reference shifted by (5.79)
    rows.row(3) = reference.dcm_velocity;
    rows.row(4) = reference.vrp;
    rows.row(5) = reference.ecmp;
    rows.row(6) = command.vrp;
    rows.row(7) = command.ecmp;
    rows.row(8) = force_estimate;
  }
  return command.external_force;
}

}  // namespace footfall
