#include "running.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace footfall {

CartesianState ballistic_state(const Vector3& position, const Vector3& velocity, double t,
                               const Vector3& gravity) {
  return {position + velocity * t + (0.5 * (t * t)) * gravity, velocity + t * gravity};
}

double time_to_apex(double vertical_velocity, double g) { return vertical_velocity / g; }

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

namespace footfall {

namespace {
constexpr int horizontal_order = 5;  // quintics: six parameters (Sec. 6.4.2)
}

std::pair<Matrix, Matrix> takeoff_rows(double stance_time, double flight_time) {
  const double T = stance_time;
  const Vector velocity = time_vector(T, horizontal_order, 1);
  const Vector landing = time_vector(T, horizontal_order, 0) + flight_time * velocity;  // (6.19)
  Matrix B(5, horizontal_order + 1), S(2, horizontal_order + 1);
  for (int d = 0; d < 3; ++d) B.row(d) = time_vector(0.0, horizontal_order, d).transpose();
  B.row(3) = time_vector(T, horizontal_order, 2).transpose();
  B.row(4) = landing.transpose();
  S.row(0) = landing.transpose();
  S.row(1) = velocity.transpose();
  return {B, S};
}

Vector mean_intersection_map(const StanceVertical& s) {
  const double T = s.stance_time, p = s.null_parameter, z = s.touchdown_height;
  const double zd = s.touchdown_velocity, g = s.g, floor = s.floor;
  Vector e(6);
  e << 1.0, T / 2.0, 0.0, std::pow(T, 3) / 4.0,
      (floor - z - zd * T / 2.0 + g * (T * T) / 6.0) / p + std::pow(T, 4) / 2.0,
      5.0 * T / (2.0 * p) * (floor - z - 5.0 * zd * T / 9.0 + 7.0 * g * (T * T) / 36.0) +
          19.0 * std::pow(T, 5) / 18.0;
  return e;
}

Matrix spread_matrix(const StanceVertical& s) {
  const double T = s.stance_time, p = s.null_parameter, zd = s.touchdown_velocity, g = s.g;
  const double v1 = s.floor - s.touchdown_height - zd * T;
  const double v2 = g * T / 2.0 - zd;
  const double v3 = 2.0 * p * (T * T) + g / 2.0;
  const double c = 5.0 / (3.0 * p);
  Matrix Phi = Matrix::Zero(6, 5);  // (6.33)
  Phi(1, 0) = 1.0;
  Phi(3, 2) = 1.0;
  Phi.row(4) << -zd / p, g / (2.0 * p), 2.0 * T, 0.0, 0.0;
  Phi.row(5) << c * v1, c * v2, c * v3, 5.0 * T / 3.0, -2.0 / 3.0;
  // T_χ (6.34): entry (i, j) is numerator T_s^(i+j+2) / denominator.
  static constexpr double numerators[5][5] = {
      {1, 1, 3, 1, 5}, {1, 4, 1, 8, 5}, {3, 1, 9, 3, 5}, {1, 8, 3, 16, 1}, {5, 5, 5, 1, 25}};
  static constexpr double denominators[5][5] = {{12, 12, 40, 15, 84},
                                                {12, 45, 12, 105, 72},
                                                {40, 12, 112, 40, 72},
                                                {15, 105, 40, 225, 15},
                                                {84, 72, 72, 15, 396}};
  Matrix moments(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      moments(i, j) = numerators[i][j] * std::pow(T, i + j + 2) / denominators[i][j];
  return Phi * moments * Phi.transpose();
}

StanceMaps stance_maps(const StanceVertical& stance, double flight_time) {
  constexpr int n = horizontal_order;
  auto [B, S] = takeoff_rows(stance.stance_time, flight_time);
  // Any right inverse G of B gives the same Ω G (Ω removes B's null direction r): G = [B₅⁻¹; 0]
  // with B₅ the first five columns, invertible for T_s > 0, which also gives r (6.11).
  const Matrix B5_inverse = B.leftCols(n).inverse();
  Vector r(n + 1);
  r.head(n) = -(B5_inverse * B.col(n));  // (6.11)
  r[n] = 1.0;
  StanceMaps maps;
  maps.spread = spread_matrix(stance);
  Matrix G = Matrix::Zero(n + 1, n);
  G.topRows(n) = B5_inverse;
  const Vector Mr = maps.spread * r;  // M is symmetric: rᵀ M = (M r)ᵀ
  maps.focusing = G - r * ((Mr.transpose() * G) / r.dot(Mr));  // (6.35)–(6.36)
  maps.mean_intersection = mean_intersection_map(stance);
  const Vector& e = maps.mean_intersection;
  const Vector omega_pi = maps.focusing.col(4);
  maps.foot_map = omega_pi / e.dot(omega_pi);  // (6.37)
  const Matrix omega_Pi = maps.focusing.leftCols(2);
  maps.touchdown_map = omega_Pi - maps.foot_map * (e.transpose() * omega_Pi);
  maps.next_touchdown = S;  // (6.39)
  return maps;
}

}  // namespace footfall

namespace footfall {

namespace {
std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0,
                   double d = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, a, b, c, d);
  return text;
}
}  // namespace

double time_to_touchdown(double height, double vertical_velocity, double touchdown_height,
                         double g) {
  const double t_apex = time_to_apex(vertical_velocity, g);
  const double radicand = t_apex * t_apex + 2.0 / g * (height - touchdown_height);
  if (radicand < 0.0)
    throw InfeasibleGait(format("the apex at %.3f m lies below the touch-down height %.3f m",
                                apex_height(height, vertical_velocity, g), touchdown_height));
  return t_apex + std::sqrt(radicand);
}

double apex_null_space_parameter(double touchdown_height, double touchdown_velocity,
                                 double stance_time, double apex, double g) {
  const double T = stance_time;
  if (!(std::isfinite(T) && T > 0.0)) throw InvalidInput("stance time T_s must be positive");
  const double radicand =
      g * (g * (T * T) - 4.0 * touchdown_velocity * T + 8.0 * (apex - touchdown_height));
  if (radicand < 0.0)
    throw InfeasibleGait(format(
        "no stance of %g s from z_TD = %.3f m, ż_TD = %.3f m/s reaches the apex %.3f m (6.17)",
        T, touchdown_height, touchdown_velocity, apex));
  const double gamma = std::sqrt(radicand);
  return (2.0 * touchdown_velocity - g * T - gamma) / (4.0 * std::pow(T, 3));
}

double rest_null_space_parameter(double touchdown_velocity, double stance_time, double g) {
  const double T = stance_time;
  if (!(std::isfinite(T) && T > 0.0)) throw InvalidInput("stance time T_s must be positive");
  return (touchdown_velocity - g * T) / (2.0 * std::pow(T, 3));
}

VerticalPlan vertical_plan_through(double touchdown_height, double touchdown_velocity,
                                   double stance_time, std::optional<double> apex, double g) {
  const double p =
      apex ? apex_null_space_parameter(touchdown_height, touchdown_velocity, stance_time, *apex, g)
           : rest_null_space_parameter(touchdown_velocity, stance_time, g);
  VerticalPlan plan{Vector(5), stance_time, p};
  plan.coefficients << touchdown_height, touchdown_velocity, -0.5 * g, -2.0 * stance_time * p,
      p;  // (6.22)
  if (apex && time_vector(stance_time, 4, 1).dot(plan.coefficients) < 0.0)  // ż_TO
    throw InfeasibleGait(format(
        "the stance would take off downwards towards the apex %.3f m (z_TD = %.3f m, ż_TD = "
        "%.3f m/s)",
        *apex, touchdown_height, touchdown_velocity));
  return plan;
}

std::vector<PreviewedStance> vertical_preview(double touchdown_height, double touchdown_velocity,
                                              const Ref<Vector>& floors,
                                              const Ref<Vector>& stance_times,
                                              const Ref<Vector>& touchdown_offsets,
                                              double apex_offset, double g) {
  const Eigen::Index n = floors.size();
  if (n < 2) throw InvalidInput("the BID preview needs at least two stances");
  if (stance_times.size() != n || touchdown_offsets.size() != n - 1)
    throw InvalidInput("one stance time per floor, one touch-down offset per later stance");
  std::vector<PreviewedStance> stances;
  stances.reserve(n);
  double z_td = touchdown_height, zd_td = touchdown_velocity;
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool last = i == n - 1;
    const std::optional<double> apex =
        last ? std::nullopt : std::optional<double>(floors[i + 1] + apex_offset);  // (6.15)
    VerticalPlan vertical = vertical_plan_through(z_td, zd_td, stance_times[i], apex, g);
    double flight = 0.0;
    if (!last) {
      const double T = vertical.stance_time;
      const double z_to = time_vector(T, 4, 0).dot(vertical.coefficients);
      const double zd_to = time_vector(T, 4, 1).dot(vertical.coefficients);
      z_td = floors[i + 1] + touchdown_offsets[i];
      flight = time_to_touchdown(z_to, zd_to, z_td, g);  // (6.6)
      zd_td = zd_to - g * flight;
    }
    const StanceVertical shape{vertical.coefficients[0], vertical.coefficients[1],
                               vertical.stance_time,     vertical.null_parameter,
                               floors[i],                g};
    StanceMaps maps = stance_maps(shape, flight);
    stances.push_back({std::move(vertical), floors[i], flight, std::move(maps)});
  }
  return stances;
}

}  // namespace footfall

namespace footfall {

Matrix horizontal_parameters(const std::vector<PreviewedStance>& stances, const Vector& touchdown,
                             const Ref<Vector>& feet) {
  const Eigen::Index n = static_cast<Eigen::Index>(stances.size());
  if (feet.size() != n) throw InvalidInput("one foothold per previewed stance");
  Matrix parameters(n, horizontal_order + 1);
  Vector tau = touchdown;
  for (Eigen::Index i = 0; i < n; ++i) {
    const StanceMaps& maps = stances[i].maps;
    const Vector p = maps.touchdown_map * tau + maps.foot_map * feet[i];  // (6.38)
    parameters.row(i) = p.transpose();
    tau = maps.next_touchdown * p;  // (6.39)
  }
  return parameters;
}

std::pair<Vector, Vector> terminal_velocity_map(const std::vector<PreviewedStance>& stances) {
  const Eigen::Index n = static_cast<Eigen::Index>(stances.size());
  if (n == 0) throw InvalidInput("a preview needs stances");
  Eigen::RowVectorXd row =
      time_vector(stances.back().vertical.stance_time, horizontal_order, 1).transpose();
  Vector foot(n);
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    if (i < n - 1)
      row = (row * stances[i + 1].maps.touchdown_map) * stances[i].maps.next_touchdown;
    foot[i] = row.dot(stances[i].maps.foot_map.transpose());
  }
  return {(row * stances[0].maps.touchdown_map).transpose(), foot};
}

double terminal_foothold(const Ref<Vector>& on_touchdown, const Ref<Vector>& on_foot,
                         const Eigen::Vector2d& touchdown, const Ref<Vector>& feet,
                         Eigen::Index index) {
  if (on_touchdown.size() != 2 || feet.size() != on_foot.size() || index < 0 ||
      index >= feet.size())
    throw InvalidInput("the rows of τ₁ (2) and of N footholds, and a foothold among them");
  const double others = on_foot.dot(feet) - on_foot[index] * feet[index];
  const double tau = on_touchdown[0] * touchdown[0] + on_touchdown[1] * touchdown[1];
  return -(tau + others) / on_foot[index];
}

}  // namespace footfall
