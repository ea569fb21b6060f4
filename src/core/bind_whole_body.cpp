// footfall._core's compiled model (rigid_body.hpp) and QP builder (whole_body_qp.hpp) for
// Python: footfall.robot.model and footfall.wbc.controller.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "daqp_qp.hpp"
#include "numpy.hpp"
#include "rigid_body.hpp"
#include "swing.hpp"
#include "whole_body_qp.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace footfall {

namespace {

// One part of a frame reference as an N-vector (finite_vector).
template <int N>
Eigen::Matrix<double, N, 1> reference_part(nb::handle value, const std::string& name) {
  return finite_vector<Eigen::Matrix<double, N, 1>>(value, name, N);
}

// The footfall.wbc.FrameReference ``reference`` of the frame task ``task`` on rows
// [first, first + count) of its frame's hybrid acceleration (linear rows 0–2, angular 3–5):
// the position with its velocity and acceleration (None: zero) where the task has linear
// rows, the orientation (a QuaternionPoint, ζ of unit norm (3.15)) where it has angular
// ones, zeros for the rest.
FrameTarget reference_target(nb::handle reference, Eigen::Index first, Eigen::Index count,
                             const std::string& task) {
  FrameTarget target{Vector3::Zero(), Vector3::Zero(), Vector3::Zero(),
                     {Vector4::Zero(), Vector4::Zero(), Vector4::Zero()}};
  const std::string name = task + " reference";
  if (first < 3) {
    const nb::object position = reference.attr("position");
    if (position.is_none()) throw InvalidInput(task + ": the reference has no position");
    target.position = reference_part<3>(position, name + " position");
    const nb::object velocity = reference.attr("velocity");
    if (!velocity.is_none()) target.velocity = reference_part<3>(velocity, name + " velocity");
    const nb::object acceleration = reference.attr("acceleration");
    if (!acceleration.is_none())
      target.acceleration = reference_part<3>(acceleration, name + " acceleration");
  }
  if (first + count > 3) {
    const nb::object orientation = reference.attr("orientation");
    if (orientation.is_none()) throw InvalidInput(task + ": the reference has no orientation");
    QuaternionReference& zeta = target.orientation;
    zeta.zeta = reference_part<4>(orientation.attr("zeta"), name + ".zeta");
    zeta.zeta_dot = reference_part<4>(orientation.attr("zeta_dot"), name + ".zeta_dot");
    zeta.zeta_ddot = reference_part<4>(orientation.attr("zeta_ddot"), name + ".zeta_ddot");
    if (std::abs(zeta.zeta.squaredNorm() - 1.0) > 2.0 * kUnitNormTolerance) {
      std::ostringstream message;
      message << name << ".zeta must be a unit quaternion (3.15), got norm "
              << std::setprecision(9) << std::fixed << zeta.zeta.norm();
      throw NotUnitQuaternion(message.str());
    }
  }
  return target;
}

// ζ, ζ̇, ζ̈ as the arrays of a footfall.math.QuaternionPoint.
nb::tuple quaternion_tuple(const QuaternionReference& point) {
  return nb::make_tuple(numpy(point.zeta), numpy(point.zeta_dot), numpy(point.zeta_ddot));
}

FrameGains frame_gains(const Eigen::Vector4d& gains) {
  return {gains[0], gains[1], {gains[2], gains[3]}};
}

// Limits as rows [q_min; q_max; q̇_min; q̇_max] (4 × n).
MotionLimits motion_limits(const Ref<Matrix>& limits) {
  if (limits.rows() != 4) throw InvalidInput("limits are 4 rows: q_min, q_max, q̇_min, q̇_max");
  return {limits.row(0).transpose(), limits.row(1).transpose(), limits.row(2).transpose(),
          limits.row(3).transpose()};
}

// Attractor gains [k_p, k_d, λ_v].
AttractorGains attractor(const Eigen::Vector3d& gains) { return {gains[0], gains[1], gains[2]}; }

}  // namespace

void bind_whole_body(nb::module_& m) {
  nb::class_<JointSpec>(m, "JointSpec")
      .def(
          "__init__",
          [](JointSpec* self, std::string name, std::string type, const Vector3& axis, int parent,
             const Matrix3& rotation, const Vector3& translation, double mass,
             const Vector3& lever, const Matrix3& inertia) {
            new (self) JointSpec{std::move(name), std::move(type), axis, parent, rotation,
                                 translation, mass, lever, inertia};
          },
          "name"_a, "type"_a, "axis"_a, "parent"_a, "rotation"_a, "translation"_a, "mass"_a,
          "lever"_a, "inertia"_a);
  nb::class_<FrameSpec>(m, "FrameSpec")
      .def(
          "__init__",
          [](FrameSpec* self, std::string name, int parent_joint, int parent_frame,
             const Matrix3& rotation, const Vector3& translation, int type) {
            new (self)
                FrameSpec{std::move(name), parent_joint, parent_frame, rotation, translation, type};
          },
          "name"_a, "parent_joint"_a, "parent_frame"_a, "rotation"_a, "translation"_a, "type"_a);

  // Every result accessor returns a read-only copy (the state, q and v, a writable one):
  // the next update leaves the arrays Python holds, and every reader of one update may
  // share them.
  nb::class_<RigidBodyDynamics>(m, "RigidBodyDynamics")
      .def(nb::init<const std::vector<JointSpec>&, const std::vector<FrameSpec>&, const Vector&>(),
           "joints"_a, "frames"_a, "armature"_a)
      .def_prop_ro("nq", &RigidBodyDynamics::nq)
      .def_prop_ro("nv", &RigidBodyDynamics::nv)
      .def_prop_ro("nframes", &RigidBodyDynamics::nframes)
      .def(
          "update",
          [](RigidBodyDynamics& d, nb::handle q, nb::handle v) {
            d.update(finite_vector<Vector>(q, "q", d.nq()), finite_vector<Vector>(v, "v", d.nv()));
          },
          "q"_a, "v"_a)
      .def("configuration", [](const RigidBodyDynamics& d) { return numpy(d.configuration()); })
      .def("velocity", [](const RigidBodyDynamics& d) { return numpy(d.velocity()); })
      .def("mass_matrix", [](const RigidBodyDynamics& d) { return numpy<FrozenArray>(d.mass_matrix()); })
      .def("inverse_mass_matrix",
           [](const RigidBodyDynamics& d) { return numpy<FrozenArray>(d.inverse_mass_matrix()); })
      .def("nonlinear_effects",
           [](const RigidBodyDynamics& d) { return numpy<FrozenArray>(d.nonlinear_effects()); })
      .def("com", [](const RigidBodyDynamics& d) { return numpy<FrozenArray>(d.com()); })
      .def("com_velocity", [](const RigidBodyDynamics& d) { return numpy<FrozenArray>(d.com_velocity()); })
      .def("com_jacobian", [](const RigidBodyDynamics& d) { return numpy<FrozenArray>(d.com_jacobian()); })
      .def("centroidal_matrix",
           [](const RigidBodyDynamics& d) { return numpy<FrozenArray>(d.centroidal_matrix()); })
      .def("centroidal_drift",
           [](const RigidBodyDynamics& d) { return numpy<FrozenArray>(d.centroidal_drift()); })
      .def(
          "frame_rotation",
          [](const RigidBodyDynamics& d, Eigen::Index frame) {
            return numpy<FrozenArray>(d.frame_rotation(frame));
          },
          "frame"_a)
      .def(
          "frame_translation",
          [](const RigidBodyDynamics& d, Eigen::Index frame) {
            return numpy<FrozenArray>(d.frame_translation(frame));
          },
          "frame"_a)
      .def(
          "frame_jacobian",
          [](RigidBodyDynamics& d, Eigen::Index frame) { return numpy<FrozenArray>(d.frame_jacobian(frame)); },
          "frame"_a)
      .def(
          "frame_drift",
          [](RigidBodyDynamics& d, Eigen::Index frame) { return numpy<FrozenArray>(d.frame_drift(frame)); },
          "frame"_a)
      // The floor of a tick's model update (benchmarks/bench_wbc.py): the update and the
      // frames' Jacobians and drifts, timed in C++ [s].
      .def(
          "timed_update",
          [](RigidBodyDynamics& d, const Ref<Vector>& q, const Ref<Vector>& v,
             const std::vector<Eigen::Index>& frames) {
            const auto start = std::chrono::steady_clock::now();
            d.update(q, v);
            for (const Eigen::Index frame : frames) {
              d.frame_jacobian(frame);
              d.frame_drift(frame);
            }
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          },
          "q"_a, "v"_a, "frames"_a);

  // Quaternion tracking (quaternion.hpp), quaternions as [η, ε] arrays.
  m.def("quaternion_from_rotation", &quaternion_from_rotation, "rotation"_a);
  m.def(
      "project_to_unit_sphere",
      [](const Vector4& zeta_nu, const Vector4& zeta_nu_dot, const Vector4& zeta_nu_ddot,
         double min_norm) -> std::optional<nb::tuple> {
        const auto point = project_to_unit_sphere(zeta_nu, zeta_nu_dot, zeta_nu_ddot, min_norm);
        if (!point) return std::nullopt;
        return quaternion_tuple(*point);
      },
      "zeta_nu"_a, "zeta_nu_dot"_a, "zeta_nu_ddot"_a, "min_norm"_a);
  // quaternion_blend (swing.hpp): None where the blend's norm is below ``min_norm``.
  m.def(
      "quaternion_blend",
      [](const Vector4& start, const Vector4& end, double t, double duration,
         double min_norm) -> std::optional<nb::tuple> {
        const auto point = quaternion_blend(start, end, t, duration, min_norm);
        if (!point) return std::nullopt;
        return quaternion_tuple(*point);
      },
      "start"_a, "end"_a, "t"_a, "duration"_a, "min_norm"_a);
  m.def("quaternion_product", &quaternion_product, "a"_a, "b"_a);
  m.def("quaternion_transposed_product", &quaternion_transposed_product, "a"_a, "b"_a);
  m.def("angular_acceleration", &angular_acceleration, "zeta"_a, "zeta_dot"_a, "zeta_ddot"_a);
  m.def(
      "regulation_acceleration",
      [](const Vector4& zeta, const Vector4& zeta_dot, const Vector4& zeta_ref_c,
         double stiffness, double damping) {
        return regulation_acceleration(zeta, zeta_dot, zeta_ref_c, {stiffness, damping});
      },
      "zeta"_a, "zeta_dot"_a, "zeta_ref_c"_a, "stiffness"_a, "damping"_a);
  m.def(
      "tracking_acceleration",
      [](const Vector4& zeta, const Vector4& zeta_dot, const Vector4& zeta_ref,
         const Vector4& zeta_ref_dot, const Vector4& zeta_ref_ddot, double stiffness,
         double damping) {
        return tracking_acceleration(zeta, zeta_dot, {zeta_ref, zeta_ref_dot, zeta_ref_ddot},
                                     {stiffness, damping});
      },
      "zeta"_a, "zeta_dot"_a, "zeta_ref"_a, "zeta_ref_dot"_a, "zeta_ref_ddot"_a, "stiffness"_a,
      "damping"_a);
  m.def(
      "angular_acceleration_command",
      [](const Vector4& zeta, const Vector3& omega, const Vector4& zeta_ref,
         const Vector4& zeta_ref_dot, const Vector4& zeta_ref_ddot, double stiffness,
         double damping) {
        return angular_acceleration_command(
            zeta, omega, {zeta_ref, zeta_ref_dot, zeta_ref_ddot}, {stiffness, damping});
      },
      "zeta"_a, "omega"_a, "zeta_ref"_a, "zeta_ref_dot"_a, "zeta_ref_ddot"_a, "stiffness"_a,
      "damping"_a);
  // A frame task's reference (a FrameReference, read by reference_target) and its gains
  // [k_p, k_d, k_ζ,p, k_ζ,d]; ``task`` names the task in errors.
  m.def(
      "frame_task_acceleration",
      [](const Matrix3& rotation, const Vector3& position,
         const Eigen::Matrix<double, 6, 1>& velocity, Eigen::Index first, Eigen::Index count,
         nb::handle reference, const Eigen::Vector4d& gains, const std::string& task) {
        return frame_task_acceleration(rotation, position, velocity, first, count,
                                       reference_target(reference, first, count, task),
                                       frame_gains(gains));
      },
      "rotation"_a, "position"_a, "velocity"_a, "first"_a, "count"_a, "reference"_a,
      "gains"_a, "task"_a);

  m.def(
      "acceleration_bounds",
      [](const Ref<Vector>& position, const Ref<Vector>& velocity, const Ref<Matrix>& limits,
         const Eigen::Vector3d& gains) {
        AccelerationBounds bounds =
            acceleration_bounds(position, velocity, motion_limits(limits), attractor(gains));
        return nb::make_tuple(std::move(bounds.lower), std::move(bounds.upper));
      },
      "position"_a, "velocity"_a, "limits"_a, "gains"_a);
  m.def("posture_acceleration", &posture_acceleration, "position"_a, "velocity"_a,
        "reference"_a, "k_p"_a, "k_d"_a);
  m.def("com_wrench_target", &com_wrench_target, "force"_a, "centroidal"_a, "velocity"_a,
        "gain"_a);

  // A swing's reference (footfall.whole_body.SwingTrajectory): polynomials as
  // (coefficients, offset, scale), times [start, end, horizontal start, horizontal end],
  // the orientation spline's two times and waypoints (2 × 4).
  nb::class_<SwingCurve>(m, "SwingCurve")
      .def(
          "__init__",
          [](SwingCurve* self, const Matrix& horizontal, double horizontal_offset,
             double horizontal_scale, const Matrix& vertical, double vertical_offset,
             double vertical_scale, const Eigen::Vector4d& times,
             const Eigen::Vector2d& orientation_times, const Ref<Matrix>& waypoints,
             double touchdown_speed) {
            if (waypoints.rows() != 2 || waypoints.cols() != 4)
              throw InvalidInput("a swing's orientation has two waypoints (2 × 4)");
            new (self) SwingCurve({horizontal, horizontal_offset, horizontal_scale},
                                  {vertical, vertical_offset, vertical_scale}, times[0], times[1],
                                  times[2], times[3], orientation_times[0], orientation_times[1],
                                  waypoints.row(0).transpose(), waypoints.row(1).transpose(),
                                  touchdown_speed);
          },
          "horizontal"_a, "horizontal_offset"_a, "horizontal_scale"_a, "vertical"_a,
          "vertical_offset"_a, "vertical_scale"_a, "times"_a, "orientation_times"_a,
          "waypoints"_a, "touchdown_speed"_a)
      // [position; velocity; acceleration] (3 × 3) and [ζ; ζ̇; ζ̈] (3 × 4) at t.
      .def(
          "evaluate",
          [](const SwingCurve& curve, double t) {
            const FrameTarget target = curve.evaluate(t);
            Matrix3 linear;
            linear << target.position.transpose(), target.velocity.transpose(),
                target.acceleration.transpose();
            Eigen::Matrix<double, 3, 4, Eigen::RowMajor> orientation;
            orientation << target.orientation.zeta.transpose(),
                target.orientation.zeta_dot.transpose(), target.orientation.zeta_ddot.transpose();
            return nb::make_tuple(numpy(linear), numpy(orientation));
          },
          "t"_a);

  nb::class_<WholeBodyQp>(m, "WholeBodyQp")
      .def(
          "__init__",
          [](WholeBodyQp* self, RigidBodyDynamics& model, const std::vector<Eigen::Index>& frames,
             const std::vector<Matrix>& bases, const std::vector<double>& weights,
             double torque_regularization, double force_regularization,
             const Vector& torque_limits, double max_contact_force, const Ref<Matrix>& joint_limits,
             const Eigen::Vector3d& attractor_gains) {
            if (bases.size() != frames.size() || weights.size() != frames.size())
              throw InvalidInput("one frame, wrench basis and weight per contact");
            std::vector<ContactSpec> contacts;
            for (std::size_t i = 0; i < frames.size(); ++i)
              contacts.push_back({frames[i], bases[i], weights[i]});
            new (self) WholeBodyQp(model, std::move(contacts), torque_regularization,
                                   force_regularization, torque_limits, max_contact_force,
                                   motion_limits(joint_limits), attractor(attractor_gains));
          },
          "model"_a, "frames"_a, "bases"_a, "weights"_a, "torque_regularization"_a,
          "force_regularization"_a, "torque_limits"_a, "max_contact_force"_a, "joint_limits"_a,
          "attractor_gains"_a,
          nb::keep_alive<1, 2>())  // it reads the model's results
      .def("begin", &WholeBodyQp::begin, "active"_a, "com_force"_a.none())
      .def("add_rows", &WholeBodyQp::add_rows, "D"_a, "d"_a, "weights"_a)
      .def("add_frame_rows", &WholeBodyQp::add_frame_rows, "frame"_a, "first"_a, "count"_a,
           "desired"_a, "weights"_a, "per_input_change"_a)
      .def(
          "add_frame_task",
          [](WholeBodyQp& qp, Eigen::Index frame, Eigen::Index first, Eigen::Index count,
             nb::handle reference, const Eigen::Vector4d& gains, const Ref<Vector>& weights,
             const std::string& task) {
            qp.add_frame_task(frame, first, count, reference_target(reference, first, count, task),
                              frame_gains(gains), weights);
          },
          "frame"_a, "first"_a, "count"_a, "reference"_a, "gains"_a, "weights"_a, "task"_a)
      .def("add_wrench_rows", &WholeBodyQp::add_wrench_rows, "desired"_a, "weights"_a)
      .def(
          "add_wrench_task",
          [](WholeBodyQp& qp, nb::handle force, double gain, const Ref<Vector>& weights) {
            qp.add_wrench_task(finite_vector<Vector3>(force, "external_force", 3), gain, weights);
          },
          "force"_a, "gain"_a, "weights"_a)
      .def("add_posture_task", &WholeBodyQp::add_posture_task, "reference"_a, "k_p"_a, "k_d"_a,
           "weights"_a)
      .def("add_joint_rows", &WholeBodyQp::add_joint_rows, "desired"_a, "weights"_a,
           "per_input_change"_a)
      .def(
          "problem",
          [](WholeBodyQp& qp, bool joint_limits) {
            QpMatrices p = qp.problem(joint_limits);  // a copy, Python's own
            return nb::make_tuple(numpy(std::move(p.H)), numpy(std::move(p.f)),
                                  numpy(std::move(p.lower)), numpy(std::move(p.upper)),
                                  numpy(std::move(p.A)), numpy(std::move(p.a_lower)),
                                  numpy(std::move(p.a_upper)));
          },
          "joint_limits"_a)
      // The same QP solved by a DAQP workspace where it is built: H, A and their bounds stay
      // in C++ (DaqpWorkspace.solve's result), and the workspace takes H and A without a copy.
      .def(
          "solve_daqp",
          [](WholeBodyQp& qp, DaqpWorkspace& workspace, bool joint_limits) {
            QpOutcome outcome = workspace.solve(qp.problem(joint_limits));
            return nb::make_tuple(outcome.exitflag, numpy(std::move(outcome.u)),
                                  outcome.iterations, outcome.seconds);
          },
          "workspace"_a, "joint_limits"_a)
      .def_prop_ro("n_act", &WholeBodyQp::n_act)
      .def_prop_ro("n_u", &WholeBodyQp::n_u)
      .def_prop_ro("row_blocks", &WholeBodyQp::row_blocks)
      .def(
          "rows",
          [](const WholeBodyQp& qp, std::size_t block) {
            const TaskRows& rows = qp.rows(block);
            return nb::make_tuple(numpy(rows.D), numpy(rows.d), numpy(rows.weights));
          },
          "block"_a)
      .def("maps",
           [](const WholeBodyQp& qp) {
             const ContactMaps& maps = qp.maps();
             nb::list soles;
             for (const Matrix& sole : maps.sole_wrenches) soles.append(numpy(sole));
             return nb::make_tuple(numpy(maps.generalized), numpy(maps.com_wrench),
                                   nb::tuple(soles));
           })
      .def("dynamics",
           [](const WholeBodyQp& qp) {
             const InputDynamics& dynamics = qp.dynamics();
             return nb::make_tuple(numpy(dynamics.Q), numpy(dynamics.multibody_acceleration));
           })
      // q̈ = q̈_MB + Q u (4.7), each active contact's wrench B_w ρ_contact and the sum of
      // their forces, for a solution u.
      .def(
          "outcome",
          [](const WholeBodyQp& qp, const Ref<Vector>& u) {
            if (u.size() != qp.n_u()) throw InvalidInput("u of the wrong size");
            const InputDynamics& dynamics = qp.dynamics();
            Vector accelerations = dynamics.multibody_acceleration;
            accelerations.noalias() += dynamics.Q * u;
            nb::list wrenches;
            Vector3 force = Vector3::Zero();
            Eigen::Index start = qp.n_act();
            for (const Matrix& basis : qp.maps().sole_wrenches) {
              Vector wrench = basis * u.segment(start, basis.cols());
              force += wrench.head<3>();
              wrenches.append(numpy<FrozenArray>(std::move(wrench)));
              start += basis.cols();
            }
            // The wrenches and their force are shared (a log, the next tick's applied force).
            return nb::make_tuple(numpy(std::move(accelerations)), wrenches,
                                  numpy<FrozenArray>(force));
          },
          "u"_a);
}

}  // namespace footfall
