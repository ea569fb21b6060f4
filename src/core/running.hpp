// The per-tick part of BID running (thesis chapter 6), and a runner's tick made of it.
//
// Python plans (footfall.running: the previewed stances, footholds and polynomials, the
// touch-down and take-off) at its events; between them every tick is the stance force of the
// plan frozen at touch-down (6.44)–(6.45), or in flight the guarded touch-down height (6.8),
// with the conditions that end them (Sec. 6.2), all here.
#pragma once

#include <limits>
#include <optional>
#include <tuple>
#include <vector>

#include "point_mass.hpp"
#include "polynomial.hpp"

namespace footfall {

struct CartesianState {
  Vector3 position, velocity;
};

// The CoM state after t [s] of flight from (x [m], ẋ [m/s]) under g [m/s²] (6.3)–(6.4).
CartesianState ballistic_state(const Vector3& position, const Vector3& velocity, double t,
                               const Vector3& gravity);

// Δt_apex = ż/g [s] (6.5); negative after the apex.
double time_to_apex(double vertical_velocity, double g);

// The apex height z + ż²/(2g) [m] of the current flight (6.14); g [m/s²] > 0.
double apex_height(double height, double vertical_velocity, double g);

// Δz_TD = min(Δz_TD,des, z − z_floor + ż²/(2g) − Δ_apex,TD,min) [m] (6.8).
double relative_touchdown_height(double height, double vertical_velocity, double floor,
                                 double desired, double min_apex_clearance, double g);

// The rows of a runner tick's diagnostics: in stance (1 or 0), stance index, target (3),
// touch-down height [m].
inline constexpr int runner_diagnostic_size = 6;

// One BID runner's tick between its events. Python (RunningController) owns the plans and
// tells it the stance or flight it is in.
class RunnerTick final : public CompiledTicks {
 public:
  RunnerTick(double mass, const Vector3& gravity, bool touchdown_from_height);

  // A stance from `start` [s] lasting T_s [s]: the CoM's horizontal polynomials (rows x, y;
  // ascending powers of the time in stance), the vertical one's from `vertical_start` [s]
  // into the stance, and the time into the stance [s] at which the vertical is planned
  // again (none: never).
  void begin_stance(double start, double stance_time, const Ref<Matrix>& horizontal,
                    const Ref<Vector>& vertical, double vertical_start,
                    std::optional<double> replan_at);
  // The stance's vertical polynomial from `vertical_start` [s] on; no replan pending.
  void set_vertical(const Ref<Vector>& vertical, double vertical_start);
  // A flight whose touch-down height follows the guard (6.8) every tick: floor [m], Δz_TD,des [m].
  void begin_guarded_flight(double floor, double desired, double min_apex_clearance);
  // A flight with a touch-down height [m] planned from the state (t0, x0, ẋ0), held while the
  // CoM stays within `tolerance` [m, m/s] of that ballistic flight.
  void hold_flight(double touchdown_height, double t0, const Vector3& x0, const Vector3& v0,
                   double tolerance);
  // What the diagnostics show of the plan: the stance index and the next foothold [m].
  void show(double index, const Vector3& target) {
    index_ = index;
    target_ = target;
  }
  void set_touchdown_height(double height) { touchdown_height_ = height; }

  // F_ext,des = m [ẍ, ÿ, z̈](t_s) − F_g (6.44)–(6.45) at t [s] of the stance [N].
  Vector3 stance_force(double t) const;

  bool event_due(double t, const Vector3& x, const Vector3& velocity) const override;
  Vector3 tick(double t, const Vector3& x, const Vector3& velocity, const Vector3& applied,
               double* diagnostics) override;
  int diagnostic_size() const override { return runner_diagnostic_size; }

  double touchdown_height() const { return touchdown_height_; }
  // The state of the last tick, (t, x, ẋ).
  const std::optional<std::tuple<double, Vector3, Vector3>>& previous() const { return previous_; }

 private:
  enum class Mode { none, stance, guarded_flight, held_flight };
  double mass_;
  Vector3 gravity_;
  bool touchdown_from_height_;
  Mode mode_ = Mode::none;
  double index_ = 0.0;
  Vector3 target_ = Vector3::Zero();
  double touchdown_height_ = -std::numeric_limits<double>::infinity();
  // stance
  double start_ = 0.0, stance_time_ = 0.0, vertical_start_ = 0.0;
  Matrix horizontal_;
  Vector vertical_;
  std::optional<double> replan_at_;
  // flight
  double floor_ = 0.0, desired_ = 0.0, clearance_ = 0.0;
  double held_time_ = 0.0, tolerance_ = 0.0;
  Vector3 held_position_, held_velocity_;
  std::optional<std::tuple<double, Vector3, Vector3>> previous_;
};

}  // namespace footfall

namespace footfall {

// What the horizontal maps need of a stance's vertical plan (6.22): z_TD [m], ż_TD [m/s],
// T_s [s], p̃_z [m/s⁴], the floor [m] and g [m/s²].
struct StanceVertical {
  double touchdown_height, touchdown_velocity, stance_time, null_parameter, floor, g;
};

// B_χ (6.18), 5 × 6, with the take-off acceleration row (see boundary_matrix in Python), and
// S (6.39), 2 × 6: the rows t_χ(T_s) + T_f t_χ̇(T_s) (6.19) and t_χ̇(T_s).
std::pair<Matrix, Matrix> takeoff_rows(double stance_time, double flight_time);

// e_χ (6.28): the stance mean of the floor intersection map d_χ(t) (6.26)–(6.27).
Vector mean_intersection_map(const StanceVertical& stance);

// M_χ = Φ T Φᵀ (6.32)–(6.34), 6 × 6: the mean-square spread pᵀ M p of the intersections.
Matrix spread_matrix(const StanceVertical& stance);

struct StanceMaps {
  Matrix touchdown_map;     // A_TD,χ (6.37), 6 × 2
  Vector foot_map;          // e_χ^⊕ (6.37), 6
  Matrix next_touchdown;    // S (6.39), 2 × 6
  Vector mean_intersection; // e_χ (6.28), 6
  Matrix focusing;          // Ω_χ B_χ⁺ (6.36), 6 × 5
  Matrix spread;            // M_χ (6.32), 6 × 6
};

// The maps (6.35)–(6.39) of a stance followed by a flight of T_f [s].
StanceMaps stance_maps(const StanceVertical& stance, double flight_time);

// Δt_TD = Δt_apex + √(Δt_apex² + 2(z − z_TD)/g) [s] (6.6), Δt_apex = ż/g (6.5); throws
// InfeasibleGait where the flight never comes down to z_TD from above it.
double time_to_touchdown(double height, double vertical_velocity, double touchdown_height,
                         double g);

// p̃_z of (6.17) for the apex [m] after a stance of T_s [s] from (z_TD [m], ż_TD [m/s]);
// throws InfeasibleGait where the radicand of Γ is negative.
double apex_null_space_parameter(double touchdown_height, double touchdown_velocity,
                                 double stance_time, double apex, double g);

// p̃_z giving ż_TO = 0: ż_TD − g T_s − 2 p̃_z T_s³ = 0 (the preview's terminal constraint).
double rest_null_space_parameter(double touchdown_velocity, double stance_time, double g);

// One stance's vertical quartic p_z = [z_TD, ż_TD, −g/2, −2 T_s p̃_z, p̃_z] (6.22).
struct VerticalPlan {
  Vector coefficients;  // ascending powers of the time in stance [s]
  double stance_time;   // T_s [s]
  double null_parameter;  // p̃_z [m/s⁴]
};

// The plan to the apex [m], or to rest (ż_TO = 0) for none; throws InfeasibleGait where
// (6.17) has no real root or the stance would take off downwards to its apex.
VerticalPlan vertical_plan_through(double touchdown_height, double touchdown_velocity,
                                   double stance_time, std::optional<double> apex, double g);

struct PreviewedStance {
  VerticalPlan vertical;
  double floor;        // z_floor,i [m]
  double flight_time;  // T_f,i [s] after it; 0 for the last
  StanceMaps maps;
};

// The chained stances of the BID preview (Sec. 6.4.1): each aims at the apex Δz_apex above
// the next floor (6.15)–(6.17), the last at rest; the flights follow from the take-offs
// (6.5)–(6.6) down to the next touch-down, Δz_TD,i above its floor.
std::vector<PreviewedStance> vertical_preview(double touchdown_height, double touchdown_velocity,
                                              const Ref<Vector>& floors,
                                              const Ref<Vector>& stance_times,
                                              const Ref<Vector>& touchdown_offsets,
                                              double apex_offset, double g);

// p_χ,i of every stance (rows, N × 6) by alternating p_i = A_TD,i τ_i + e_i^⊕ χ_foot,i (6.38)
// and τ_{i+1} = S_i p_i (6.39), from the first touch-down state τ₁ [m, m/s] and the footholds.
Matrix horizontal_parameters(const std::vector<PreviewedStance>& stances, const Vector& touchdown,
                             const Ref<Vector>& feet);

// The rows of χ̇_TO,N in τ₁ (2) and in the footholds (N) (6.40)–(6.41): backwards from
// h_N = t_χ̇(T_s,N)ᵀ, h_i = h_{i+1} A_TD,i+1 S_i; the foot row is h_i e_i^⊕, the touch-down
// row h_1 A_TD,1.
std::pair<Vector, Vector> terminal_velocity_map(const std::vector<PreviewedStance>& stances);

// (6.42): χ_foot,index [m] that makes χ̇_TO,N = on_touchdown·τ₁ + on_foot·χ_foot = 0 with the
// other footholds `feet` [m] held (its entry `index` ignored), for τ₁ [m, m/s].
double terminal_foothold(const Ref<Vector>& on_touchdown, const Ref<Vector>& on_foot,
                         const Eigen::Vector2d& touchdown, const Ref<Vector>& feet,
                         Eigen::Index index);

}  // namespace footfall
