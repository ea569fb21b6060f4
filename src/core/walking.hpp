// The per-tick formulas of 3D DCM walking (thesis chapter 5), and a walker's tick made of them.
//
// Python plans (footfall.walking: the contact sequence, the phase-boundary DCMs (5.42)–(5.43),
// step adjustment) at its events; between them every tick is the reference within one
// transition phase (5.34), (5.38), (5.41), (5.44)–(5.45), the tracking law with leaning
// (5.47), (5.78)–(5.86) and the disturbance observer (5.75)–(5.76), all here.
#pragma once

#include <optional>

#include "point_mass.hpp"

namespace footfall {

struct BlendWeights {
  double w, w_dot, w_ddot;
};

// w(t) = τ³(10 − 15τ + 6τ²) with τ = t/T held in [0, 1], and its rates (5.34)–(5.36).
BlendWeights quintic_blend_weights(double t, double duration);

// Row i is (w, ẇ, ẅ) at tᵢ.
Matrix quintic_blend_weight_rows(const Ref<Vector>& t, double duration);

struct PhaseShape {
  double eps, s;
};

// ε_i(t) = e^((t − T)/b) and s_i(t) of (5.41) for the time t ∈ [0, T] in a phase.
PhaseShape phase_shape(double t, double T, double b);

// What the reference needs of one transition phase at every instant of it (5.34), (5.44).
struct DcmPhase {
  double start_time;          // [s]
  double duration;            // T [s]
  Vector3 vrp_start;          // r_vrp,ini [m]
  Vector3 to_final_dcm;       // ξ_ref,end − r_vrp,ini [m]
  Vector3 vrp_change;         // r_vrp,end − r_vrp,ini [m]
  Vector3 ecmp_start;         // r_ecmp,ini [m]
  Vector3 ecmp_change;        // r_ecmp,end − r_ecmp,ini [m]
  Vector3 start_height_change;  // r_vrp,ini − r_ecmp,ini − [0, 0, Δz_vrp]: blended out as the eCMP [m]
};

struct DcmPoint {
  Vector3 dcm, dcm_velocity, vrp, ecmp;
  double time_in_phase;  // t₁ [s]
};

// ξ_ref,1 (5.44), ξ̇_ref,1 (5.45), r_vrp,ref,1 (5.38) and r_ecmp,ref,1 (5.34) at time t [s].
DcmPoint dcm_reference(const DcmPhase& phase, double t, double b, double dz_vrp);

// The gains and model of the VRP law (5.47).
struct DcmLaw {
  double mass;     // m [kg]
  double b;        // [s] (5.29)
  double r1, r2;   // (5.50)–(5.51) [-]
  Vector3 weight;  // F_g = m g [N]
};

struct DcmTracking {
  Vector3 vrp;             // r_vrp,des [m]
  Vector3 external_force;  // F_ext,des [N]
  Vector3 ecmp;            // r_ecmp,des [m]
  Vector3 lean;            // the references' shift by leaning [m]
};

// −(b²/m) F̂ of (5.78)–(5.79), horizontal only [m].
Vector3 lean_shift(const Vector3& force_estimate, double b, double mass);

// (5.47) on the references shifted by leaning; F_ext,des = (m/b²)(x − r_vrp,des) − F_g − F̂,
// for r₁ = 0 (5.86). x and ξ [m], F̂ [N] (zero: no leaning).
DcmTracking dcm_track(const DcmLaw& law, const Vector3& x, const Vector3& dcm,
                      const Vector3& vrp_ref, const Vector3& dcm_ref,
                      const Vector3& force_estimate);

// Momentum-based estimate of the unknown force on the CoM (5.75)–(5.76), limited in norm with
// back-calculation anti-windup.
class DisturbanceObserver {
 public:
  DisturbanceObserver(double mass, double gain, const Vector3& initial_velocity,
                      double force_limit);
  // F̂_k = k_F (m ẋ_k − p̂_k) (5.75), limited; kept as the estimate.
  const Vector3& estimate_from(const Vector3& velocity);
  // p̂ += (F_known + F̂) Δt (5.76), with F_known = F_ext + F_g [N].
  void advance(const Vector3& known_force, double dt);
  const Vector3& estimate() const { return estimate_; }

 private:
  double mass_, gain_, force_limit_;
  Vector3 momentum_;
  Vector3 estimate_ = Vector3::Zero();
};

// The state of the walker's tick at one of its point-foot adjustment moments.
struct WalkerSnapshot {
  double time;
  Vector3 position, velocity, force_estimate;
};

// The rows of a walker tick's diagnostics, in the order of WalkerTick::diagnostic_names.
inline constexpr int walker_diagnostic_rows = 9;

// One DCM walker's tick between its events: observer, reference, tracking, and the clock of
// its point-foot step adjustment. Python (WalkingController) owns the plan and tells it the
// phase, the next touch-down and whether the next foothold may move.
class WalkerTick final : public CompiledTicks {
 public:
  WalkerTick(const DcmLaw& law, double dz_vrp, bool leaning, const DisturbanceObserver& observer,
             double adjustment_period, bool keep_snapshots);

  // The phase in force for valid_from ≤ t < valid_until [s].
  void set_phase(const DcmPhase& phase, double valid_from, double valid_until);
  // When the next footstep is placed [s] (∞: none left).
  void set_next_placement(double time) { next_placement_ = time; }
  // Whether point-foot step adjustment may move the next foothold now.
  void set_adjusting(bool adjusting) { adjusting_ = adjusting; }
  // At a placement: the next adjustment moment is the next tick; the snapshot is dropped.
  void restart_adjustments();

  bool event_due(double t, const Vector3& x, const Vector3& velocity) const override;
  // F_ext,des [N]; diagnostics: walker_diagnostic_rows × 3, row-major. `applied` is the
  // contact force applied since the last tick (the observer's F_ext).
  Vector3 tick(double t, const Vector3& x, const Vector3& velocity, const Vector3& applied,
               double* diagnostics) override;
  int diagnostic_size() const override { return 3 * walker_diagnostic_rows; }

  std::optional<double> last_time() const { return last_time_; }
  const Vector3& last_force() const { return last_force_; }
  const std::optional<WalkerSnapshot>& snapshot() const { return snapshot_; }
  // Whether the last tick was an adjustment moment.
  bool adjustment_due() const { return adjustment_due_; }

 private:
  DcmLaw law_;
  double dz_vrp_;
  bool leaning_;
  DisturbanceObserver observer_;
  double adjustment_period_;
  bool keep_snapshots_;
  std::optional<DcmPhase> phase_;
  double valid_from_ = 0.0, valid_until_ = 0.0;
  double next_placement_;
  bool adjusting_ = false;
  double next_adjustment_;
  bool adjustment_due_ = false;
  std::optional<WalkerSnapshot> snapshot_;
  std::optional<double> last_time_;
  Vector3 last_force_;
};

}  // namespace footfall
