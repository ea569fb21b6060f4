#include "point_mass.hpp"

#include <cmath>
#include <limits>

namespace footfall {

Vector3 point_foot_leg_force(const Vector3& desired, const Vector3& com, const Vector3& foot) {
  const Vector3 leg = foot - com;
  const double length = std::sqrt(leg.dot(leg));
  if (!(length > 0.0))
    throw InvalidInput("the leg direction is undefined: CoM at the foot, or NaN");
  const Vector3 u = leg / length;
  const double along = u.dot(desired);
  return along < 0.0 ? Vector3(along * u) : Vector3::Zero();
}

PointMassLoop::PointMassLoop(double mass, double dt, Eigen::Index steps, bool project,
                             const Vector3& position, const Vector3& velocity,
                             const Vector3& gravity, Rows3 forces, Rows3 kicks,
                             int diagnostic_size)
    : mass_(mass),
      dt_(dt),
      steps_(steps),
      project_(project),
      position_(position),
      velocity_(velocity),
      gravity_(gravity),
      forces_(std::move(forces)),
      kicks_(std::move(kicks)),
      times_(steps + 1),
      com_(steps + 1, 3),
      com_velocity_(steps + 1, 3),
      stance_foot_(steps + 1, 3),
      applied_force_(steps + 1, 3),
      perturbation_(steps + 1, 3),
      diagnostics_(steps + 1, diagnostic_size) {
  if (!(mass > 0.0 && dt > 0.0 && steps >= 0))
    throw InvalidInput("a point-mass loop needs a positive mass and step and steps >= 0");
  for (const Rows3* rows : {&forces_, &kicks_})
    if (rows->rows() != 0 && rows->rows() != steps + 1)
      throw InvalidInput("perturbation forces and kicks need one row per tick, or none");
}

void PointMassLoop::record(const Vector3& desired, const std::optional<Vector3>& foot,
                           const double* diagnostics) {
  if (tick_ > steps_) throw InvalidInput("every tick of the loop is recorded");
  foot_ = foot;
  if (foot)
    applied_ = project_ ? point_foot_leg_force(desired, position_, *foot) : desired;
  else
    applied_ = Vector3::Zero();
  const Eigen::Index k = tick_;
  times_[k] = time();
  com_.row(k) = position_;
  com_velocity_.row(k) = velocity_;
  stance_foot_.row(k) =
      foot ? *foot : Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  applied_force_.row(k) = applied_;
  perturbation_.row(k) = forces_.rows() ? Vector3(forces_.row(k)) : Vector3::Zero();
  if (diagnostics && diagnostics_.cols())
    diagnostics_.row(k) = Eigen::Map<const Eigen::RowVectorXd>(diagnostics, diagnostics_.cols());
}

void PointMassLoop::advance() {
  if (tick_ >= steps_) throw InvalidInput("the loop is at its last tick");
  const Eigen::Index k = tick_;
  const Vector3 total = forces_.rows() ? Vector3(applied_ + forces_.row(k).transpose()) : applied_;
  const Vector3 acceleration = total / mass_ + gravity_;
  position_ = position_ + dt_ * velocity_ + (0.5 * (dt_ * dt_)) * acceleration;
  velocity_ = velocity_ + dt_ * acceleration;
  if (kicks_.rows()) velocity_ += kicks_.row(k).transpose();
  ++tick_;
}

void PointMassLoop::run(CompiledTicks& controller, Eigen::Index until) {
  if (controller.diagnostic_size() != diagnostics_.cols())
    throw InvalidInput("the controller's diagnostics do not fit the loop's log");
  until = std::min(until, steps_);
  Eigen::RowVectorXd row(diagnostics_.cols());
  while (tick_ < until) {
    const double t = time();
    if (controller.event_due(t, position_, velocity_)) return;
    const Vector3 desired = controller.tick(t, position_, velocity_, applied_, row.data());
    record(desired, foot_, row.data());
    advance();
  }
}

}  // namespace footfall
