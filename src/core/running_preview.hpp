// The BID preview solved as one call (thesis Sec. 6.4.3, 6.7.2): from a flight state, or at a
// touch-down, the N chained stances (running.hpp's vertical_preview), the footholds the
// reference asks for, kept from crossing (Fig. 6.7), the first foothold of the targeting
// (6.42) and active leg length control (6.53), iterated.
//
// The reference and the gait stay Python's (footfall.running: a foothold list, a joystick or
// a user's reference, the gait design of Sec. 6.7.1), asked through callbacks for what a
// preview needs of them; everything between is here.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "running.hpp"

namespace footfall {

// A desired foothold [m], the heading of travel there [rad] and its foot's lateral sign (+1
// left, −1 right).
struct DesiredFoothold {
  Vector3 position;
  double heading;
  double lateral_sign;
};

// Δz_TD,des, Δz_apex,des [m] above the floor, T_s and T_f [s] of a touch-down.
struct GaitParameters {
  double touchdown_height, apex_height, stance_time, flight_time;
};

// The foothold of stance `index` touching down at `time` [s], and the gait of a touch-down
// at `time` [s].
using FootholdSource = std::function<DesiredFoothold(int index, double time)>;
using GaitSource = std::function<GaitParameters(double time)>;

// `foothold` [m] moved onto its side (lateral sign) of `other` [m] by at least `margin` [m]
// across the heading [rad] at `other`: the projection onto that half-plane (Fig. 6.7); only
// x and y change. Returns whether it moved.
bool keep_side(Vector3& foothold, const Vector3& other, double heading, double lateral_sign,
               double margin);

// Rows [1, end) of `footholds` (consecutive footholds of alternating feet, n × 3 [m]) each
// kept on its side of the one before it (keep_side), in order; `headings` [rad] and
// `lateral_signs` of each foothold.
void avoid_cross_over(Matrix& footholds, const std::vector<double>& headings,
                      const std::vector<double>& lateral_signs, double margin, Eigen::Index end);

// Δz_TD,n+1 = min(Δz_TD,des, (l_max / l_n) Δz_TD,n) [m] (6.53).
double adjusted_touchdown_height(double current, double desired, double leg_length,
                                 double max_leg_length);

struct PreviewSettings {
  Eigen::Index stances;                    // N ≥ 2
  double min_apex_clearance;               // Δ_apex,TD,min [m] of the guard (6.8)
  std::optional<double> cross_over_margin; // [m]; none: no cross-over avoidance
  std::optional<double> max_touchdown_leg; // l_leg,TD,max [m] of (6.53); none: no control
  int leg_length_iterations;               // of (6.53)
  bool footholds_follow_time;              // the reference's footholds depend on the time
  double g;                                // [m/s²]
};

// The foot placed before the preview's first foothold and the heading [rad] there.
struct PlacedFoot {
  Vector3 position;
  double heading;
};

// A solved preview.
struct Preview {
  std::vector<PreviewedStance> stances;
  Matrix feet;               // N × 3 [m], the first the control variable
  Matrix parameters[2];      // p_χ,i of x and y, N × 6 each
  Vector touchdown_offsets;  // Δz_TD,i [m] above each floor, N
  double touchdown_time;     // [s] of the first stance
  double touchdown_height;   // [m] of the first touch-down
};

class BidPreview {
 public:
  explicit BidPreview(const PreviewSettings& settings);

  // The preview from the state (x, ẋ) at `t` [s] in flight towards stance `first` on
  // `floor` [m], or (`touchdown`, the foot [m]) at its touch-down; the desired touch-down
  // height is the gait's at `gait_time` [s]. In flight the first touch-down lies at
  // z_floor + Δz_TD,1, Δz_TD,1 limited by the guard (6.8), and the first foothold is free
  // (kept on its side of `placed`); (6.53) lowers every touch-down, the first in flight
  // included, until the previewed legs fit. Each foothold is asked of `footholds` once.
  Preview plan(double t, const Vector3& position, const Vector3& velocity, int first,
               double floor, const std::optional<Vector3>& touchdown, double gait_time,
               const std::optional<PlacedFoot>& placed, const FootholdSource& footholds,
               const GaitSource& gait) const;


 private:
  struct Asked;  // the reference's answers within one plan()
  Preview solve(double touchdown_time, const Vector3& position, const Vector3& velocity,
                int first, const std::optional<Vector3>& fixed_first, const Vector& offsets,
                const std::optional<PlacedFoot>& placed, Asked& asked,
                const GaitSource& gait) const;
  Vector touchdown_legs(const Preview& preview, const Vector3& position) const;

  PreviewSettings settings_;
};

}  // namespace footfall
