// The BID preview solved as one call (running_preview.hpp).
#include "running_preview.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace footfall {

bool keep_side(Vector3& foothold, const Vector3& other, double heading, double lateral_sign,
               double margin) {
  const double left_x = -std::sin(heading), left_y = std::cos(heading);  // left of travel
  const double lateral =
      ((foothold[0] - other[0]) * left_x + (foothold[1] - other[1]) * left_y) * lateral_sign;
  if (lateral >= margin) return false;
  const double shift = (margin - lateral) * lateral_sign;
  foothold[0] += shift * left_x;
  foothold[1] += shift * left_y;
  return true;
}

void avoid_cross_over(Matrix& footholds, const std::vector<double>& headings,
                      const std::vector<double>& lateral_signs, double margin, Eigen::Index end) {
  if (footholds.cols() != 3 || end > footholds.rows() ||
      headings.size() != static_cast<std::size_t>(footholds.rows()) ||
      lateral_signs.size() != headings.size())
    throw InvalidInput("footholds (n × 3) with a heading and a side each");
  for (Eigen::Index i = 1; i < end; ++i) {
    Vector3 foot = footholds.row(i).transpose();
    if (keep_side(foot, footholds.row(i - 1).transpose(),
                  headings[static_cast<std::size_t>(i - 1)],
                  lateral_signs[static_cast<std::size_t>(i)], margin))
      footholds.row(i) = foot.transpose();
  }
}

double adjusted_touchdown_height(double current, double desired, double leg_length,
                                 double max_leg_length) {
  return std::min(desired, max_leg_length / leg_length * current);
}

// The reference's footholds asked within one plan(): its solves ask for the same ones again.
struct BidPreview::Asked {
  const FootholdSource& source;
  std::vector<std::pair<std::pair<int, double>, DesiredFoothold>> answers;

  DesiredFoothold operator()(int index, double time) {
    for (const auto& [key, answer] : answers)
      if (key.first == index && key.second == time) return answer;
    DesiredFoothold answer = source(index, time);
    if (!answer.position.allFinite() || !std::isfinite(answer.heading))
      throw NonFinite("the reference's foothold must be finite");
    answers.emplace_back(std::make_pair(index, time), answer);
    return answer;
  }
};

BidPreview::BidPreview(const PreviewSettings& settings) : settings_(settings) {
  if (settings.stances < 2) throw InvalidInput("the BID preview needs N >= 2 stances");
  if (settings.leg_length_iterations < 0)
    throw InvalidInput("leg_length_iterations must be >= 0");
  if (settings.max_touchdown_leg && !(*settings.max_touchdown_leg > 0.0))
    throw InvalidInput("max_touchdown_leg must be positive");
  if (!(settings.g > 0.0)) throw InvalidInput("g must be positive");
}

Preview BidPreview::plan(double t, const Vector3& position, const Vector3& velocity, int first,
                         double floor, const std::optional<Vector3>& touchdown, double gait_time,
                         const std::optional<PlacedFoot>& placed,
                         const FootholdSource& footholds, const GaitSource& gait) const {
  const PreviewSettings& s = settings_;
  const double desired = gait(gait_time).touchdown_height;
  Vector offsets = Vector::Constant(s.stances, desired);
  double guard = 0.0;
  if (!touchdown) {
    guard = relative_touchdown_height(position.z(), velocity.z(), floor, desired,
                                      s.min_apex_clearance, s.g);  // (6.8)
    offsets[0] = guard;
  }
  Asked asked{footholds, {}};
  Preview preview;
  for (int iteration = 0;; ++iteration) {
    double start = t;
    CartesianState state{position, velocity};
    if (!touchdown) {  // (6.7)
      const double dt = time_to_touchdown(position.z(), velocity.z(), floor + offsets[0], s.g);
      state = ballistic_state(position, velocity, dt, Vector3(0.0, 0.0, -s.g));
      start = t + dt;
    }
    preview = solve(start, state.position, state.velocity, first, touchdown, offsets, placed,
                    asked, gait);
    if (!s.max_touchdown_leg || iteration == s.leg_length_iterations) break;
    const Vector legs = touchdown_legs(preview, state.position);
    Vector adjusted(s.stances);
    for (Eigen::Index j = 0; j < s.stances; ++j)  // (6.53)
      adjusted[j] = adjusted_touchdown_height(offsets[j], desired, legs[j], *s.max_touchdown_leg);
    adjusted[0] = touchdown ? offsets[0] : std::min(adjusted[0], guard);  // landed: as it is
    // np.allclose's test (rtol 1e-5, atol 1e-8)
    if (((adjusted - offsets).cwiseAbs().array() <= 1e-8 + 1e-5 * offsets.cwiseAbs().array())
            .all())
      break;
    offsets = adjusted;
  }
  preview.touchdown_height = floor + offsets[0];
  return preview;
}

Preview BidPreview::solve(double touchdown_time, const Vector3& position,
                          const Vector3& velocity, int first,
                          const std::optional<Vector3>& fixed_first, const Vector& offsets,
                          const std::optional<PlacedFoot>& placed, Asked& asked,
                          const GaitSource& gait_at) const {
  const PreviewSettings& s = settings_;
  const Eigen::Index n = s.stances;
  const GaitParameters gait = gait_at(touchdown_time);
  Preview preview;
  preview.touchdown_offsets = offsets;
  preview.touchdown_time = touchdown_time;
  Matrix& feet = preview.feet;
  std::vector<double> headings(static_cast<std::size_t>(n)), sides(headings.size());
  // The desired footholds at the touch-downs after the flights given, kept from crossing.
  const auto ask = [&](const std::vector<double>& flights) {
    feet.resize(n, 3);
    double time = touchdown_time;
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto k = static_cast<std::size_t>(j);
      if (j > 0) time = time + gait.stance_time + flights[k - 1];
      const DesiredFoothold foothold = asked(first + static_cast<int>(j), time);
      feet.row(j) = foothold.position.transpose();
      headings[k] = foothold.heading;
      sides[k] = foothold.lateral_sign;
    }
    if (s.cross_over_margin)  // the previewed ones: neither the first nor the last
      avoid_cross_over(feet, headings, sides, *s.cross_over_margin, n - 1);
    if (fixed_first) feet.row(0) = fixed_first->transpose();
  };
  // A touch-down above the apex (a robot landing early from a high flight) takes off to an
  // apex just above itself: no stance takes off downwards to its apex.
  const auto chain = [&]() {
    const double apex =
        std::max(gait.apex_height, position.z() - feet(0, 2) + s.min_apex_clearance);
    preview.stances = vertical_preview(position.z(), velocity.z(), feet.col(2),
                                       Vector::Constant(n, gait.stance_time), offsets.tail(n - 1),
                                       apex, s.g);
  };
  ask(std::vector<double>(static_cast<std::size_t>(n - 1), gait.flight_time));
  chain();
  if (s.footholds_follow_time) {  // the footholds at the previewed touch-down times
    const Vector floors = feet.col(2);
    std::vector<double> flights;
    for (Eigen::Index j = 0; j + 1 < n; ++j)
      flights.push_back(preview.stances[static_cast<std::size_t>(j)].flight_time);
    ask(flights);
    if (feet.col(2) != floors) chain();  // other floors, other vertical plans
  }
  if (!fixed_first) {  // (6.42): the first foothold stops the last stance (6.40)–(6.41)
    const auto [on_touchdown, on_foot] = terminal_velocity_map(preview.stances);
    const auto foothold = [&, &on_touchdown = on_touchdown, &on_foot = on_foot](
                              Eigen::Index axis, Eigen::Index index) {
      return terminal_foothold(on_touchdown, on_foot,
                               Eigen::Vector2d(position[axis], velocity[axis]), feet.col(axis),
                               index);
    };
    for (Eigen::Index axis = 0; axis < 2; ++axis) feet(0, axis) = foothold(axis, 0);
    if (s.cross_over_margin && placed) {
      // Beyond the foot placed before it, the first is moved onto the margin's line and the
      // second takes over the terminal constraint; the second is kept on its side of the
      // first either way (the first was targeted after the second was kept from crossing
      // the desired one).
      Vector3 foot = feet.row(0).transpose();
      if (keep_side(foot, placed->position, placed->heading, sides[0], *s.cross_over_margin)) {
        feet.row(0) = foot.transpose();
        for (Eigen::Index axis = 0; axis < 2; ++axis) feet(1, axis) = foothold(axis, 1);
      }
      Vector3 second = feet.row(1).transpose();
      if (keep_side(second, foot, headings[0], sides[1], *s.cross_over_margin))
        feet.row(1) = second.transpose();
    }
  }
  for (Eigen::Index axis = 0; axis < 2; ++axis)
    preview.parameters[axis] = horizontal_parameters(
        preview.stances, Vector(Eigen::Vector2d(position[axis], velocity[axis])), feet.col(axis));
  return preview;
}

Vector BidPreview::touchdown_legs(const Preview& preview, const Vector3& position) const {
  const Eigen::Index n = settings_.stances;
  Vector legs(n);
  Vector3 td = position;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Vector3 leg = td - preview.feet.row(j).transpose();
    legs[j] = std::sqrt(leg.dot(leg));
    if (j + 1 < n) {  // (6.39): the next touch-down
      const auto& next = preview.stances[static_cast<std::size_t>(j)].maps.next_touchdown;
      td = Vector3(preview.parameters[0].row(j).dot(next.row(0)),
                   preview.parameters[1].row(j).dot(next.row(0)),
                   preview.feet(j + 1, 2) + preview.touchdown_offsets[j + 1]);
    }
  }
  return legs;
}

}  // namespace footfall
