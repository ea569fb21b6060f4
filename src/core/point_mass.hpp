// The point-mass simulator of footfall.sim.point_mass (thesis Sec. 5.4.1, 6.8.1): the leg's
// force (5.87)/(6.46), the exact zero-order-hold step, the log, and a loop that runs a
// compiled controller's ticks between the events its Python side handles.
#pragma once

#include <optional>

#include "types.hpp"

namespace footfall {

// The part u uᵀ F_des of a desired force [N] that a massless point-foot leg from the CoM x
// to the foot [m] can push with, u the unit leg vector; a pull is zero (5.87), (6.46).
Vector3 point_foot_leg_force(const Vector3& desired, const Vector3& com, const Vector3& foot);

// A reduced-model controller whose ticks between its events run compiled.
class CompiledTicks {
 public:
  virtual ~CompiledTicks() = default;
  // Whether the tick at t [s] in the CoM state (x [m], ẋ [m/s]) needs the controller's
  // Python update (its plan changes).
  virtual bool event_due(double t, const Vector3& x, const Vector3& velocity) const = 0;
  // F_ext,des [N] at t for the CoM state; the diagnostics' diagnostic_size() values written.
  virtual Vector3 tick(double t, const Vector3& x, const Vector3& velocity,
                       const Vector3& applied, double* diagnostics) = 0;
  virtual int diagnostic_size() const = 0;
};

using Rows3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// The closed loop of a point mass and its controller at ticks k Δt, k = 0 … steps.
//
// Each tick is recorded (time, CoM state, stance foot, the leg's force, the perturbation,
// the controller's diagnostics), then advanced: the force held over the step, so that
// x += ẋΔt + ½ẍΔt², ẋ += ẍΔt is exact, and a push's velocity change added at its tick's end.
class PointMassLoop {
 public:
  // forces and kicks: the perturbation force [N] and the pushes' velocity change [m/s] per
  // tick, steps + 1 rows each, or none.
  PointMassLoop(double mass, double dt, Eigen::Index steps, bool project,
                const Vector3& position, const Vector3& velocity, const Vector3& gravity,
                Rows3 forces, Rows3 kicks, int diagnostic_size);

  Eigen::Index tick() const { return tick_; }
  Eigen::Index steps() const { return steps_; }
  double time() const { return static_cast<double>(tick_) * dt_; }
  const Vector3& position() const { return position_; }
  const Vector3& velocity() const { return velocity_; }
  // The leg's force over the last step [N]: what the controller is told was applied.
  const Vector3& applied() const { return applied_; }

  // Record this tick: the controller asked for `desired` [N] standing on `foot` [m] (none:
  // no support, no force); `diagnostics` has diagnostic_size values, or none.
  void record(const Vector3& desired, const std::optional<Vector3>& foot,
              const double* diagnostics);
  // Step to the next tick.
  void advance();
  // Record and advance the ticks before `until` while `controller` has no event due.
  void run(CompiledTicks& controller, Eigen::Index until);

  // The log, steps + 1 rows; those before tick() (and tick() itself once recorded) are set.
  const Vector& times() const { return times_; }
  const Rows3& com() const { return com_; }
  const Rows3& com_velocity() const { return com_velocity_; }
  const Rows3& stance_foot() const { return stance_foot_; }
  const Rows3& applied_force() const { return applied_force_; }
  const Rows3& perturbation() const { return perturbation_; }
  const Matrix& diagnostics() const { return diagnostics_; }

 private:
  double mass_, dt_;
  Eigen::Index steps_;
  bool project_;
  Vector3 position_, velocity_, gravity_;
  Rows3 forces_, kicks_;
  Eigen::Index tick_ = 0;
  Vector3 applied_ = Vector3::Zero();
  std::optional<Vector3> foot_;  // the stance foot of the last recorded tick
  Vector times_;
  Rows3 com_, com_velocity_, stance_foot_, applied_force_, perturbation_;
  Matrix diagnostics_;
};

}  // namespace footfall
