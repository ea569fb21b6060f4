// footfall._core: the compiled per-tick formulas of the whole-body controller and of the
// reduced models' point-mass simulation.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <typeinfo>

#include "daqp_qp.hpp"
#include "numpy.hpp"
#include "wbc.hpp"

namespace nb = nanobind;
using namespace nb::literals;
using namespace footfall;

namespace footfall {
void bind_reduced(nb::module_& m);     // bind_reduced.cpp
void bind_whole_body(nb::module_& m);  // bind_whole_body.cpp
}

namespace {

// A Python sequence of arrays (a list of task matrices, say) as Eigen views: of the arrays
// themselves where they are C-contiguous float64, else of converted copies.
template <typename T>
struct Views {
  using Array = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;
  static constexpr std::size_t ndim = T::ColsAtCompileTime == 1 ? 1 : 2;

  std::vector<Array> arrays;  // held: refs point into them
  std::vector<T> copies;      // never reallocated: refs point into it
  std::vector<Ref<T>> refs;

  explicit Views(const nb::sequence& items) {
    const std::size_t size = nb::len(items);
    arrays.reserve(size);
    copies.reserve(size);
    refs.reserve(size);
    for (nb::handle item : items) {
      Array array;
      if (nb::try_cast(item, array, false) && array.ndim() == ndim) {
        arrays.push_back(array);
        if constexpr (ndim == 1)
          refs.emplace_back(Eigen::Map<const T>(array.data(), array.shape(0)));
        else
          refs.emplace_back(Eigen::Map<const T>(array.data(), array.shape(0), array.shape(1)));
        continue;
      }
      try {
        copies.push_back(nb::cast<T>(item));
      } catch (const std::bad_cast&) {
        throw nb::type_error("task rows must be numeric arrays");
      }
      refs.emplace_back(copies.back());
    }
  }
};

// Eigen checks no shapes in a release build: a mismatch is refused here, as a ValueError.
void require(bool condition, const char* message) {
  if (!condition) throw nb::value_error(message);
}

nb::tuple rows_tuple(TaskRows&& rows) {
  return nb::make_tuple(numpy(std::move(rows.D)), numpy(std::move(rows.d)),
                        numpy(std::move(rows.weights)));
}

}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "The compiled per-tick formulas of footfall's controllers.";
  m.attr("daqp_version") = FOOTFALL_DAQP_VERSION;  // of the C solver compiled in
  m.attr("UNIT_NORM_TOLERANCE") = kUnitNormTolerance;
  m.attr("MIN_PROJECTION_NORM") = kMinProjectionNorm;
  // A formula's bad input is footfall's own error (imported when raised: footfall imports
  // this module).
  nb::register_exception_translator([](const std::exception_ptr& error, void*) {
    try {
      std::rethrow_exception(error);
    } catch (const NonFinite& invalid) {
      nb::object type = nb::module_::import_("footfall.errors").attr("NonFiniteValueError");
      PyErr_SetString(type.ptr(), invalid.what());
    } catch (const NotUnitQuaternion& invalid) {
      nb::object type = nb::module_::import_("footfall.errors").attr("NotUnitQuaternionError");
      PyErr_SetString(type.ptr(), invalid.what());
    } catch (const InvalidInput& invalid) {
      nb::object type = nb::module_::import_("footfall.errors").attr("InvalidInputError");
      PyErr_SetString(type.ptr(), invalid.what());
    } catch (const InfeasibleGait& infeasible) {
      nb::object type = nb::module_::import_("footfall.errors").attr("InfeasibleGaitError");
      PyErr_SetString(type.ptr(), infeasible.what());
    }
  });
  bind_reduced(m);
  bind_whole_body(m);

  m.def(
      "contact_maps",
      [](const std::vector<Matrix3>& rotations, const std::vector<Vector3>& origins,
         const std::vector<Matrix>& jacobians, const std::vector<Matrix>& bases,
         const Vector3& com, Eigen::Index nv) {
        const std::size_t k = rotations.size();
        require(origins.size() == k && jacobians.size() == k && bases.size() == k,
                "one rotation, origin, Jacobian and basis per contact");
        std::vector<SoleState> soles;
        soles.reserve(k);
        for (std::size_t i = 0; i < k; ++i) {
          require(jacobians[i].rows() == 6 && jacobians[i].cols() == nv && bases[i].rows() == 6,
                  "a contact needs a 6 × nv Jacobian and a 6-row wrench basis");
          soles.push_back({rotations[i], origins[i], jacobians[i], bases[i]});
        }
        ContactMaps maps = contact_maps(soles, com, nv);
        return nb::make_tuple(std::move(maps.generalized), std::move(maps.com_wrench),
                              nb::tuple(nb::cast(std::move(maps.sole_wrenches))));
      },
      "rotations"_a, "origins"_a, "jacobians"_a, "bases"_a, "com"_a, "nv"_a);

  m.def(
      "input_dynamics",
      [](const Ref<Matrix>& inverse_mass_matrix, const Ref<Vector>& nonlinear,
         const Ref<Matrix>& generalized, const Ref<Matrix>& com_jacobian,
         const std::optional<Vector3>& com_force) {
        const Eigen::Index nv = inverse_mass_matrix.rows();
        require(nv > 6 && inverse_mass_matrix.cols() == nv && nonlinear.size() == nv &&
                    generalized.rows() == nv && com_jacobian.rows() == 3 &&
                    com_jacobian.cols() == nv,
                "input dynamics of inconsistent shapes");
        InputDynamics dynamics =
            input_dynamics(inverse_mass_matrix, nonlinear, generalized, com_jacobian, com_force);
        return nb::make_tuple(numpy(std::move(dynamics.Q)),
                              numpy(std::move(dynamics.multibody_acceleration)));
      },
      "inverse_mass_matrix"_a, "nonlinear"_a, "generalized"_a, "com_jacobian"_a,
      "com_force"_a.none());

  m.def(
      "acceleration_rows",
      [](const Ref<Matrix>& jacobian, const Ref<Vector>& drift, const Ref<Vector>& desired,
         const Ref<Matrix>& Q, const Ref<Vector>& multibody_acceleration,
         const Ref<Vector>& weights, bool per_input_change) {
        const Eigen::Index rows = jacobian.rows();
        require(jacobian.cols() == Q.rows() && multibody_acceleration.size() == Q.rows() &&
                    drift.size() == rows && desired.size() == rows && weights.size() == rows,
                "acceleration rows of inconsistent shapes");
        return rows_tuple(acceleration_rows(jacobian, drift, desired, Q, multibody_acceleration,
                                            weights, per_input_change));
      },
      "jacobian"_a, "drift"_a, "desired"_a, "Q"_a, "multibody_acceleration"_a, "weights"_a,
      "per_input_change"_a);

  m.def(
      "input_change_weights",
      [](const Ref<Matrix>& D, const Ref<Vector>& weights) {
        require(weights.size() == D.rows(), "one weight per row");
        return input_change_weights(D, weights);
      },
      "D"_a, "weights"_a);

  m.def(
      "assemble",
      [](const nb::sequence& maps, const nb::sequence& targets, const nb::sequence& weights,
         const Ref<Vector>& regularization) {
        const Views<Matrix> D_views(maps);
        const Views<Vector> d_views(targets), w_views(weights);
        const auto& D = D_views.refs;
        const auto& d = d_views.refs;
        const auto& w = w_views.refs;
        const Eigen::Index n = regularization.size();
        require(d.size() == D.size() && w.size() == D.size(),
                "one map, target and weight vector per task");
        for (std::size_t i = 0; i < D.size(); ++i)
          require(D[i].cols() == n && d[i].size() == D[i].rows() && w[i].size() == D[i].rows(),
                  "task rows of inconsistent shapes");
        Objective objective = assemble(D, d, w, regularization);
        return nb::make_tuple(numpy(std::move(objective.H)), numpy(std::move(objective.f)));
      },
      "maps"_a, "targets"_a, "weights"_a, "regularization"_a);

  nb::class_<DaqpWorkspace>(m, "DaqpWorkspace")
      .def(nb::init<>())
      .def(
          "solve",
          [](DaqpWorkspace& self, const Ref<Matrix>& H, const Ref<Vector>& f,
             const Ref<Vector>& lower, const Ref<Vector>& upper, const Ref<Matrix>& A,
             const Ref<Vector>& a_lower, const Ref<Vector>& a_upper) {
            const Eigen::Index n = H.rows(), m = A.rows();
            require(H.cols() == n && f.size() == n && lower.size() == n && upper.size() == n &&
                        (A.cols() == n || m == 0) && a_lower.size() == m && a_upper.size() == m,
                    "a QP of inconsistent shapes");
            QpOutcome outcome = self.solve(H, f, lower, upper, A, a_lower, a_upper);
            return nb::make_tuple(outcome.exitflag, numpy(std::move(outcome.u)), outcome.iterations,
                                  outcome.seconds);
          },
          "H"_a, "f"_a, "lower"_a, "upper"_a, "A"_a, "a_lower"_a, "a_upper"_a)
      .def("reset", &DaqpWorkspace::reset);
}
