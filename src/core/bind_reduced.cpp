// footfall._core's reduced-model part: DCM walking per tick and the point-mass loop.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include "numpy.hpp"
#include "point_mass.hpp"
#include "running.hpp"
#include "joystick.hpp"
#include "running_preview.hpp"
#include "walking.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace footfall {

namespace {
nb::tuple maps_tuple(StanceMaps&& maps) {
  return nb::make_tuple(numpy(std::move(maps.touchdown_map)), numpy(std::move(maps.foot_map)),
                        numpy(std::move(maps.next_touchdown)),
                        numpy(std::move(maps.mean_intersection)), numpy(std::move(maps.focusing)),
                        numpy(std::move(maps.spread)));
}
}  // namespace

void bind_reduced(nb::module_& m) {
  m.def(
      "quintic_blend_weights",
      [](double t, double duration) {
        const BlendWeights w = quintic_blend_weights(t, duration);
        return nb::make_tuple(w.w, w.w_dot, w.w_ddot);
      },
      "t"_a, "duration"_a);
  m.def(
      "quintic_blend_weight_rows",
      [](const Ref<Vector>& t, double duration) {
        return numpy(quintic_blend_weight_rows(t, duration));
      },
      "t"_a, "duration"_a);
  m.def(
      "phase_shape",
      [](double t, double T, double b) {
        const PhaseShape shape = phase_shape(t, T, b);
        return nb::make_tuple(shape.eps, shape.s);
      },
      "t"_a, "T"_a, "b"_a);
  m.def(
      "point_foot_leg_force",
      [](const Vector3& desired, const Vector3& com, const Vector3& foot) {
        return numpy(point_foot_leg_force(desired, com, foot));
      },
      "desired"_a, "com"_a, "foot"_a);
  m.def(
      "lean_shift",
      [](const Vector3& force_estimate, double b, double mass) {
        return numpy(lean_shift(force_estimate, b, mass));
      },
      "force_estimate"_a, "b"_a, "mass"_a);

  nb::class_<DcmPhase>(m, "DcmPhase")
      .def(
          "__init__",
          [](DcmPhase* self, double start_time, double duration, const Vector3& vrp_start,
             const Vector3& to_final_dcm, const Vector3& vrp_change, const Vector3& ecmp_start,
             const Vector3& ecmp_change, const Vector3& start_height_change) {
            new (self) DcmPhase{start_time, duration, vrp_start, to_final_dcm,
                                vrp_change, ecmp_start, ecmp_change, start_height_change};
          },
          "start_time"_a, "duration"_a, "vrp_start"_a, "to_final_dcm"_a, "vrp_change"_a,
          "ecmp_start"_a, "ecmp_change"_a, "start_height_change"_a);
  m.def(
      "dcm_reference",
      [](const DcmPhase& phase, double t, double b, double dz_vrp) {
        DcmPoint p = dcm_reference(phase, t, b, dz_vrp);
        return nb::make_tuple(numpy(p.dcm), numpy(p.dcm_velocity), numpy(p.vrp), numpy(p.ecmp),
                              p.time_in_phase);
      },
      "phase"_a, "t"_a, "b"_a, "dz_vrp"_a);

  nb::class_<DcmLaw>(m, "DcmLaw")
      .def(
          "__init__",
          [](DcmLaw* self, double mass, double b, double r1, double r2, const Vector3& weight) {
            new (self) DcmLaw{mass, b, r1, r2, weight};
          },
          "mass"_a, "b"_a, "r1"_a, "r2"_a, "weight"_a);
  m.def(
      "dcm_track",
      [](const DcmLaw& law, const Vector3& x, const Vector3& dcm, const Vector3& vrp_ref,
         const Vector3& dcm_ref, const Vector3& force_estimate) {
        DcmTracking c = dcm_track(law, x, dcm, vrp_ref, dcm_ref, force_estimate);
        return nb::make_tuple(numpy(c.vrp), numpy(c.external_force), numpy(c.ecmp),
                              numpy(c.lean));
      },
      "law"_a, "x"_a, "dcm"_a, "vrp_ref"_a, "dcm_ref"_a, "force_estimate"_a);

  nb::class_<DisturbanceObserver>(m, "DisturbanceObserver")
      .def(nb::init<double, double, const Vector3&, double>(), "mass"_a, "gain"_a,
           "initial_velocity"_a, "force_limit"_a)
      .def(
          "estimate_from",
          [](DisturbanceObserver& self, const Vector3& velocity) {
            return numpy(Vector3(self.estimate_from(velocity)));
          },
          "velocity"_a)
      .def("advance", &DisturbanceObserver::advance, "known_force"_a, "dt"_a)
      .def_prop_ro("estimate",
                   [](const DisturbanceObserver& self) { return numpy(Vector3(self.estimate())); }, nb::rv_policy::move);

  nb::class_<CompiledTicks>(m, "CompiledTicks")
      .def("event_due", &CompiledTicks::event_due, "t"_a, "x"_a, "velocity"_a)
      .def_prop_ro("diagnostic_size", &CompiledTicks::diagnostic_size);

  nb::class_<WalkerTick, CompiledTicks>(m, "WalkerTick")
      .def(nb::init<const DcmLaw&, double, bool, const DisturbanceObserver&, double, bool>(),
           "law"_a, "dz_vrp"_a, "leaning"_a, "observer"_a, "adjustment_period"_a,
           "keep_snapshots"_a)
      .def("set_phase", &WalkerTick::set_phase, "phase"_a, "valid_from"_a, "valid_until"_a)
      .def("set_next_placement", &WalkerTick::set_next_placement, "time"_a)
      .def("set_adjusting", &WalkerTick::set_adjusting, "adjusting"_a)
      .def("restart_adjustments", &WalkerTick::restart_adjustments)
      .def(
          "tick",
          [](WalkerTick& self, double t, const Vector3& x, const Vector3& velocity,
             nb::handle applied) {
            Eigen::Matrix<double, walker_diagnostic_rows, 3, Eigen::RowMajor> diagnostics;
            const Vector3 force =
                self.tick(t, x, velocity,
                          finite_vector<Vector3>(applied, "applied_external_force", 3),
                          diagnostics.data());
            return nb::make_tuple(numpy(force), numpy(diagnostics));
          },
          "t"_a, "x"_a, "velocity"_a, "applied"_a)
      .def_prop_ro("last_time", &WalkerTick::last_time)
      .def_prop_ro("last_force",
                   [](const WalkerTick& self) { return numpy(Vector3(self.last_force())); }, nb::rv_policy::move)
      .def_prop_ro("adjustment_due", &WalkerTick::adjustment_due)
      .def_prop_ro("snapshot", [](const WalkerTick& self) -> nb::object {
        const auto& s = self.snapshot();
        if (!s) return nb::none();
        return nb::make_tuple(s->time, numpy(Vector3(s->position)), numpy(Vector3(s->velocity)),
                              numpy(Vector3(s->force_estimate)));
      }, nb::rv_policy::move);

  m.def(
      "time_vector",
      [](double t, int order, int derivative) { return numpy(time_vector(t, order, derivative)); },
      "t"_a, "order"_a, "derivative"_a);
  m.def(
      "time_matrix",
      [](const Ref<Vector>& t, const Ref<Eigen::VectorXi>& derivatives, int order) {
        return numpy(time_matrix(t, derivatives, order));
      },
      "t"_a, "derivatives"_a, "order"_a);
  m.def(
      "polynomial_through",
      [](const Ref<Vector>& times, const Ref<Eigen::VectorXi>& derivatives,
         const Ref<Matrix>& values) {
        ConditionedPolynomial p = polynomial_through(times, derivatives, values);
        return nb::make_tuple(numpy(std::move(p.coefficients)), p.offset, p.scale,
                              p.condition_number);
      },
      "times"_a, "derivatives"_a, "values"_a);
  m.def(
      "polynomial_values",
      [](const Ref<Matrix>& coefficients, double offset, double scale, const Ref<Vector>& t,
         int derivative) {
        return numpy(polynomial_values(coefficients, offset, scale, t, derivative));
      },
      "coefficients"_a, "offset"_a, "scale"_a, "t"_a, "derivative"_a);
  m.def(
      "polynomial_sample",
      [](const Ref<Matrix>& coefficients, double offset, double scale, double t) {
        return numpy(polynomial_sample(coefficients, offset, scale, t));
      },
      "coefficients"_a, "offset"_a, "scale"_a, "t"_a);
  m.def(
      "ballistic_state",
      [](const Vector3& position, const Vector3& velocity, double t, const Vector3& gravity) {
        CartesianState s = ballistic_state(position, velocity, t, gravity);
        return nb::make_tuple(numpy(s.position), numpy(s.velocity));
      },
      "position"_a, "velocity"_a, "t"_a, "gravity"_a);
  m.def("time_to_apex", &time_to_apex, "vertical_velocity"_a, "g"_a);
  m.def("apex_height", &apex_height, "height"_a, "vertical_velocity"_a, "g"_a);
  m.def("relative_touchdown_height", &relative_touchdown_height, "height"_a,
        "vertical_velocity"_a, "floor"_a, "desired"_a, "min_apex_clearance"_a, "g"_a);

  nb::class_<StanceVertical>(m, "StanceVertical")
      .def(
          "__init__",
          [](StanceVertical* self, double touchdown_height, double touchdown_velocity,
             double stance_time, double null_parameter, double floor, double g) {
            new (self) StanceVertical{touchdown_height, touchdown_velocity, stance_time,
                                      null_parameter, floor, g};
          },
          "touchdown_height"_a, "touchdown_velocity"_a, "stance_time"_a, "null_parameter"_a,
          "floor"_a, "g"_a);
  m.def(
      "takeoff_rows",
      [](double stance_time, double flight_time) {
        auto [B, S] = takeoff_rows(stance_time, flight_time);
        return nb::make_tuple(numpy(std::move(B)), numpy(std::move(S)));
      },
      "stance_time"_a, "flight_time"_a);
  m.def(
      "mean_intersection_map",
      [](const StanceVertical& stance) { return numpy(mean_intersection_map(stance)); },
      "stance"_a);
  m.def(
      "spread_matrix", [](const StanceVertical& stance) { return numpy(spread_matrix(stance)); },
      "stance"_a);
  m.def(
      "stance_maps",
      [](const StanceVertical& stance, double flight_time) {
        StanceMaps maps = stance_maps(stance, flight_time);
        return maps_tuple(std::move(maps));
      },
      "stance"_a, "flight_time"_a);

  m.def("time_to_touchdown", &time_to_touchdown, "height"_a, "vertical_velocity"_a,
        "touchdown_height"_a, "g"_a);
  m.def("apex_null_space_parameter", &apex_null_space_parameter, "touchdown_height"_a,
        "touchdown_velocity"_a, "stance_time"_a, "apex"_a, "g"_a);
  m.def("rest_null_space_parameter", &rest_null_space_parameter, "touchdown_velocity"_a,
        "stance_time"_a, "g"_a);
  m.def(
      "vertical_plan_through",
      [](double touchdown_height, double touchdown_velocity, double stance_time,
         std::optional<double> apex, double g) {
        VerticalPlan plan =
            vertical_plan_through(touchdown_height, touchdown_velocity, stance_time, apex, g);
        return nb::make_tuple(numpy(std::move(plan.coefficients)), plan.null_parameter);
      },
      "touchdown_height"_a, "touchdown_velocity"_a, "stance_time"_a, "apex"_a.none(), "g"_a);
  m.def(
      "vertical_preview",
      [](double touchdown_height, double touchdown_velocity, const Ref<Vector>& floors,
         const Ref<Vector>& stance_times, const Ref<Vector>& touchdown_offsets,
         double apex_offset, double g) {
        std::vector<PreviewedStance> stances =
            vertical_preview(touchdown_height, touchdown_velocity, floors, stance_times,
                             touchdown_offsets, apex_offset, g);
        nb::list out;
        for (PreviewedStance& s : stances) {
          out.append(nb::make_tuple(numpy(std::move(s.vertical.coefficients)),
                                    s.vertical.stance_time, s.vertical.null_parameter, s.floor,
                                    s.flight_time, maps_tuple(std::move(s.maps))));
        }
        return out;
      },
      "touchdown_height"_a, "touchdown_velocity"_a, "floors"_a, "stance_times"_a,
      "touchdown_offsets"_a, "apex_offset"_a, "g"_a);

  // A preview's stances from Python's StanceMaps (touchdown, foot, next rows): their maps,
  // the last stance's time ``last_stance_time`` [s].
  auto stance_list = [](const nb::sequence& items, double last_stance_time) {
    std::vector<PreviewedStance> stances;
    stances.reserve(nb::len(items));
    for (nb::handle item : items) {
      PreviewedStance stance{};
      StanceMaps& maps = stance.maps;
      maps.touchdown_map = nb::cast<Matrix>(item.attr("touchdown_map"));
      maps.foot_map = nb::cast<Vector>(item.attr("foot_map"));
      maps.next_touchdown = nb::cast<Matrix>(item.attr("next_touchdown"));
      if (maps.touchdown_map.rows() != 6 || maps.touchdown_map.cols() != 2 ||
          maps.foot_map.size() != 6 || maps.next_touchdown.rows() != 2 ||
          maps.next_touchdown.cols() != 6)
        throw InvalidInput("stance maps of the wrong shape");
      stances.push_back(std::move(stance));
    }
    if (!stances.empty()) stances.back().vertical.stance_time = last_stance_time;
    return stances;
  };
  // Per horizontal axis k (rows of τ₁, columns of the footholds): a (k, N, 6) array.
  m.def(
      "horizontal_parameters",
      [stance_list](const nb::sequence& maps, const Ref<Matrix>& touchdown,
                    const Ref<Matrix>& feet) {
        const std::vector<PreviewedStance> stances = stance_list(maps, 0.0);
        const Eigen::Index axes = touchdown.rows(), n = static_cast<Eigen::Index>(stances.size());
        if (touchdown.cols() != 2 || feet.rows() != n || feet.cols() != axes)
          throw InvalidInput("touch-down states (k × 2) and footholds (N × k) of k axes");
        Matrix all(axes * n, 6);
        for (Eigen::Index axis = 0; axis < axes; ++axis)
          all.middleRows(axis * n, n) =
              horizontal_parameters(stances, touchdown.row(axis).transpose(), feet.col(axis));
        Array out = numpy(std::move(all));
        return out.cast().attr("reshape")(axes, n, 6);
      },
      "maps"_a, "touchdown"_a, "feet"_a);
  m.def(
      "terminal_velocity_map",
      [stance_list](const nb::sequence& maps, double last_stance_time) {
        auto [touchdown, foot] = terminal_velocity_map(stance_list(maps, last_stance_time));
        return nb::make_tuple(numpy(std::move(touchdown)), numpy(std::move(foot)));
      },
      "maps"_a, "last_stance_time"_a);

  m.def("terminal_foothold", &terminal_foothold, "on_touchdown"_a, "on_foot"_a, "touchdown"_a,
        "feet"_a, "index"_a);
  m.def(
      "keep_side",
      [](const Vector3& foothold, const Vector3& other, double heading, double lateral_sign,
         double margin) {
        Vector3 kept = foothold;
        const bool moved = keep_side(kept, other, heading, lateral_sign, margin);
        return nb::make_tuple(numpy(kept), moved);
      },
      "foothold"_a, "other"_a, "heading"_a, "lateral_sign"_a, "margin"_a);
  m.def(
      "avoid_cross_over",
      [](const Ref<Matrix>& footholds, const std::vector<double>& headings,
         const std::vector<double>& lateral_signs, double margin, Eigen::Index end) {
        Matrix kept = footholds;
        avoid_cross_over(kept, headings, lateral_signs, margin, end);
        return numpy(std::move(kept));
      },
      "footholds"_a, "headings"_a, "lateral_signs"_a, "margin"_a, "end"_a);
  m.def("adjusted_touchdown_height", &adjusted_touchdown_height, "current"_a, "desired"_a,
        "leg_length"_a, "max_leg_length"_a);

  m.def(
      "beside_path",
      [](double x, double y, double heading, double lateral_offset, double lateral_sign,
         double height) {
        const DesiredFoothold f =
            beside_path(Vector3(x, y, heading), lateral_offset, lateral_sign, height);
        return nb::make_tuple(numpy(f.position), f.heading);
      },
      "x"_a, "y"_a, "heading"_a, "lateral_offset"_a, "lateral_sign"_a, "height"_a);
  nb::class_<JoystickPath>(m, "JoystickPath")
      .def(nb::init<Vector, double, Vector, Vector, Vector, Vector>(), "grid"_a, "resolution"_a,
           "x"_a, "y"_a, "heading"_a, "speed"_a)
      .def(
          "pose",
          [](const JoystickPath& self, double t) {
            const Vector3 p = self.pose(t);
            return nb::make_tuple(p[0], p[1], p[2]);
          },
          "t"_a)
      .def("speed", &JoystickPath::speed, "t"_a)
      // read-only copies: the grid must stay increasing
      .def_prop_ro(
          "grid", [](const JoystickPath& p) { return numpy<FrozenArray>(Vector(p.grid())); },
          nb::rv_policy::move)
      .def_prop_ro(
          "x", [](const JoystickPath& p) { return numpy<FrozenArray>(Vector(p.x())); },
          nb::rv_policy::move)
      .def_prop_ro(
          "y", [](const JoystickPath& p) { return numpy<FrozenArray>(Vector(p.y())); },
          nb::rv_policy::move)
      .def_prop_ro("heading",
                   [](const JoystickPath& p) { return numpy<FrozenArray>(Vector(p.heading())); },
                   nb::rv_policy::move)
      .def_prop_ro("speeds",
                   [](const JoystickPath& p) { return numpy<FrozenArray>(Vector(p.speeds())); },
                   nb::rv_policy::move);
  nb::class_<JoystickFootholds>(m, "JoystickFootholds")
      .def(
          "__init__",
          [](JoystickFootholds* self, const JoystickPath& path, double lateral_offset,
             double first_sign, double height) {
            new (self) JoystickFootholds{&path, lateral_offset, first_sign, height};
          },
          "path"_a, "lateral_offset"_a, "first_sign"_a, "height"_a, nb::keep_alive<1, 2>());

  nb::class_<BidPreview>(m, "BidPreview")
      .def(
          "__init__",
          [](BidPreview* self, Eigen::Index stances, double min_apex_clearance,
             std::optional<double> cross_over_margin, std::optional<double> max_touchdown_leg,
             int leg_length_iterations, bool footholds_follow_time, double g) {
            new (self) BidPreview(PreviewSettings{stances, min_apex_clearance, cross_over_margin,
                                                  max_touchdown_leg, leg_length_iterations,
                                                  footholds_follow_time, g});
          },
          "stances"_a, "min_apex_clearance"_a, "cross_over_margin"_a.none(),
          "max_touchdown_leg"_a.none(), "leg_length_iterations"_a, "footholds_follow_time"_a,
          "g"_a)
      .def(
          "plan",
          [](const BidPreview& self, double t, const Vector3& position, const Vector3& velocity,
             int first, double floor, const std::optional<Vector3>& touchdown, double gait_time,
             const std::optional<Vector3>& placed, double placed_heading,
             nb::handle footholds, const nb::callable& gait) {
            // A joystick's footholds compiled, or the reference's DesiredFoothold (position,
            // heading, side) from a callable; the gait's GaitParameters.
            FootholdSource source;
            if (nb::isinstance<JoystickFootholds>(footholds)) {
              source = nb::cast<JoystickFootholds>(footholds);
            } else {
              source = [footholds](int index, double time) {
                const nb::object answer = footholds(index, time);
                return DesiredFoothold{
                    finite_vector<Vector3>(answer[0], "the reference's foothold", 3),
                    nb::cast<double>(answer[1]),
                    nb::cast<double>(answer[2].attr("lateral_sign"))};
              };
            }
            const GaitSource gait_at = [&gait](double time) {
              const nb::object g = gait(time);
              return GaitParameters{
                  nb::cast<double>(g.attr("touchdown_height")),
                  nb::cast<double>(g.attr("apex_height")),
                  nb::cast<double>(g.attr("stance_time")),
                  nb::cast<double>(g.attr("flight_time"))};
            };
            std::optional<PlacedFoot> before;
            if (placed) before = PlacedFoot{*placed, placed_heading};
            Preview preview = self.plan(t, position, velocity, first, floor, touchdown, gait_time,
                                        before, source, gait_at);
            const Eigen::Index n = preview.feet.rows();
            Matrix parameters(2 * n, 6);  // (2, N, 6): x, then y
            parameters << preview.parameters[0], preview.parameters[1];
            VerticalPlan& vertical = preview.stances.front().vertical;
            Array parameters_xy = numpy(std::move(parameters));
            return nb::make_tuple(numpy(std::move(vertical.coefficients)), vertical.stance_time,
                                  vertical.null_parameter, numpy(std::move(preview.feet)),
                                  parameters_xy.cast().attr("reshape")(2, n, 6),
                                  preview.touchdown_time, preview.touchdown_height);
          },
          "t"_a, "position"_a, "velocity"_a, "first"_a, "floor"_a, "touchdown"_a.none(),
          "gait_time"_a, "placed"_a.none(), "placed_heading"_a, "footholds"_a, "gait"_a);

  nb::class_<RunnerTick, CompiledTicks>(m, "RunnerTick")
      .def(nb::init<double, const Vector3&, bool>(), "mass"_a, "gravity"_a,
           "touchdown_from_height"_a)
      .def("begin_stance", &RunnerTick::begin_stance, "start"_a, "stance_time"_a,
           "horizontal"_a, "vertical"_a, "vertical_start"_a, "replan_at"_a.none())
      .def("set_vertical", &RunnerTick::set_vertical, "vertical"_a, "vertical_start"_a)
      .def("begin_guarded_flight", &RunnerTick::begin_guarded_flight, "floor"_a, "desired"_a,
           "min_apex_clearance"_a)
      .def("hold_flight", &RunnerTick::hold_flight, "touchdown_height"_a, "t0"_a, "x0"_a,
           "v0"_a, "tolerance"_a)
      .def("show", &RunnerTick::show, "index"_a, "target"_a)
      .def("set_touchdown_height", &RunnerTick::set_touchdown_height, "height"_a)
      .def(
          "tick",
          [](RunnerTick& self, double t, const Vector3& x, const Vector3& velocity) {
            Eigen::Matrix<double, runner_diagnostic_size, 1> diagnostics;
            const Vector3 force = self.tick(t, x, velocity, Vector3::Zero(), diagnostics.data());
            return nb::make_tuple(numpy(force), numpy(diagnostics));
          },
          "t"_a, "x"_a, "velocity"_a)
      .def_prop_ro("touchdown_height", &RunnerTick::touchdown_height)
      .def_prop_ro("previous", [](const RunnerTick& self) -> nb::object {
        const auto& p = self.previous();
        if (!p) return nb::none();
        return nb::make_tuple(std::get<0>(*p), numpy(Vector3(std::get<1>(*p))),
                              numpy(Vector3(std::get<2>(*p))));
      }, nb::rv_policy::move);

  nb::class_<PointMassLoop>(m, "PointMassLoop")
      .def(nb::init<double, double, Eigen::Index, bool, const Vector3&, const Vector3&,
                    const Vector3&, Rows3, Rows3, int>(),
           "mass"_a, "dt"_a, "steps"_a, "project"_a, "position"_a, "velocity"_a, "gravity"_a,
           "forces"_a, "kicks"_a, "diagnostic_size"_a)
      .def_prop_ro("tick", &PointMassLoop::tick)
      .def_prop_ro("time", &PointMassLoop::time)
      .def_prop_ro("position", [](const PointMassLoop& s) { return numpy(Vector3(s.position())); }, nb::rv_policy::move)
      .def_prop_ro("velocity", [](const PointMassLoop& s) { return numpy(Vector3(s.velocity())); }, nb::rv_policy::move)
      .def_prop_ro("applied", [](const PointMassLoop& s) { return numpy(Vector3(s.applied())); }, nb::rv_policy::move)
      .def(
          "record",
          [](PointMassLoop& self, const Vector3& desired, const std::optional<Vector3>& foot,
             const std::optional<Eigen::VectorXd>& diagnostics) {
            self.record(desired, foot, diagnostics ? diagnostics->data() : nullptr);
          },
          "desired"_a, "foot"_a.none(), "diagnostics"_a.none())
      .def("advance", &PointMassLoop::advance)
      .def("run", &PointMassLoop::run, "controller"_a, "until"_a)
      .def_prop_ro("times", &PointMassLoop::times, nb::rv_policy::reference_internal)
      .def_prop_ro("com", &PointMassLoop::com, nb::rv_policy::reference_internal)
      .def_prop_ro("com_velocity", &PointMassLoop::com_velocity,
                   nb::rv_policy::reference_internal)
      .def_prop_ro("stance_foot", &PointMassLoop::stance_foot, nb::rv_policy::reference_internal)
      .def_prop_ro("applied_force", &PointMassLoop::applied_force,
                   nb::rv_policy::reference_internal)
      .def_prop_ro("perturbation", &PointMassLoop::perturbation,
                   nb::rv_policy::reference_internal)
      .def_prop_ro("diagnostics", &PointMassLoop::diagnostics, nb::rv_policy::reference_internal);
}

}  // namespace footfall
