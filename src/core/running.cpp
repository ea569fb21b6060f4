#include "running.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace footfall {

Vector time_vector(double t, int order, int derivative) {
  if (order < 0 || derivative < 0) throw InvalidInput("order and derivative must be >= 0");
  Vector row = Vector::Zero(order + 1);
  for (int k = derivative; k <= order; ++k) {
    double falling = 1.0;  // k!/(k−d)!
    for (int j = k - derivative + 1; j <= k; ++j) falling *= j;
    row[k] = falling * std::pow(t, static_cast<double>(k - derivative));
  }
  return row;
}

CartesianState ballistic_state(const Vector3& position, const Vector3& velocity, double t,
                               const Vector3& gravity) {
  return {position + velocity * t + (0.5 * (t * t)) * gravity, velocity + t * gravity};
}

double apex_height(double height, double vertical_velocity, double g) {
  return height + vertical_velocity * vertical_velocity / (2.0 * g);
}

double relative_touchdown_height(double height, double vertical_velocity, double floor,
                                 double desired, double min_apex_clearance, double g) {
  return std::min(desired,
                  apex_height(height, vertical_velocity, g) - floor - min_apex_clearance);
}

RunnerTick::RunnerTick(double mass, const Vector3& gravity, bool touchdown_from_height)
    : mass_(mass), gravity_(gravity), touchdown_from_height_(touchdown_from_height) {
  if (!(mass > 0.0)) throw InvalidInput("a runner's mass must be positive");
}

void RunnerTick::begin_stance(double start, double stance_time, const Ref<Matrix>& horizontal,
                              const Ref<Vector>& vertical, double vertical_start,
                              std::optional<double> replan_at) {
  if (horizontal.rows() != 2 || horizontal.cols() < 3 || vertical.size() < 3)
    throw InvalidInput("a stance needs x and y polynomials and a vertical one, of order >= 2");
  mode_ = Mode::stance;
  start_ = start;
  stance_time_ = stance_time;
  horizontal_ = horizontal;
  vertical_ = vertical;
  vertical_start_ = vertical_start;
  replan_at_ = replan_at;
}

void RunnerTick::set_vertical(const Ref<Vector>& vertical, double vertical_start) {
  vertical_ = vertical;
  vertical_start_ = vertical_start;
  replan_at_.reset();
}

void RunnerTick::begin_guarded_flight(double floor, double desired, double min_apex_clearance) {
  mode_ = Mode::guarded_flight;
  floor_ = floor;
  desired_ = desired;
  clearance_ = min_apex_clearance;
}

void RunnerTick::hold_flight(double touchdown_height, double t0, const Vector3& x0,
                             const Vector3& v0, double tolerance) {
  mode_ = Mode::held_flight;
  touchdown_height_ = touchdown_height;
  held_time_ = t0;
  held_position_ = x0;
  held_velocity_ = v0;
  tolerance_ = tolerance;
}

Vector3 RunnerTick::stance_force(double t) const {
  if (mode_ != Mode::stance) throw InvalidInput("the runner is not in stance");
  const double t_s = t - start_;
  const Vector horizontal = horizontal_ * time_vector(t_s, horizontal_.cols() - 1, 2);
  const double vertical =
      time_vector(t_s - vertical_start_, vertical_.size() - 1, 2).dot(vertical_);
  return mass_ * Vector3(horizontal[0], horizontal[1], vertical) - mass_ * gravity_;
}

bool RunnerTick::event_due(double t, const Vector3& x, const Vector3& velocity) const {
  switch (mode_) {
    case Mode::none:
      return true;
    case Mode::stance:
      return t - start_ >= stance_time_ || (replan_at_ && t - start_ >= *replan_at_);
    case Mode::guarded_flight:
    case Mode::held_flight:
      break;
  }
  if (touchdown_from_height_ && x.z() < touchdown_height_ && velocity.z() < 0.0) return true;
  if (mode_ == Mode::held_flight) {
    const CartesianState expected =
        ballistic_state(held_position_, held_velocity_, t - held_time_, gravity_);
    return !((expected.position - x).cwiseAbs().maxCoeff() < tolerance_ &&
             (expected.velocity - velocity).cwiseAbs().maxCoeff() < tolerance_);
  }
  return false;
}

Vector3 RunnerTick::tick(double t, const Vector3& x, const Vector3& velocity, const Vector3&,
                         double* diagnostics) {
  if (mode_ == Mode::none) throw InvalidInput("the runner's tick has no stance or flight");
  Vector3 force = Vector3::Zero();
  if (mode_ == Mode::stance)
    force = stance_force(t);
  else if (mode_ == Mode::guarded_flight)
    touchdown_height_ = floor_ + relative_touchdown_height(x.z(), velocity.z(), floor_, desired_,
                                                           clearance_, -gravity_.z());
  previous_ = std::make_tuple(t, x, velocity);
  if (diagnostics) {
    diagnostics[0] = mode_ == Mode::stance ? 1.0 : 0.0;
    diagnostics[1] = index_;
    for (int i = 0; i < 3; ++i) diagnostics[2 + i] = target_[i];
    diagnostics[5] = touchdown_height_;
  }
  return force;
}

}  // namespace footfall
