// NumPy arrays into and out of footfall._core: arguments checked as footfall's own
// functions check them, results handed over as arrays that own them.
#pragma once

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>  // the name passed to as_array

#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

#include "types.hpp"

namespace footfall {

namespace nb = nanobind;

using Array = nb::ndarray<nb::numpy, double>;
using FrozenArray = nb::ndarray<nb::numpy, const double>;  // read-only in NumPy

// An Eigen vector or row-major matrix as a NumPy array that owns it (read-only with
// A = FrozenArray). nanobind's own caster copies arrays under 1 KB through NumPy's copy(),
// four times the cost (2 µs a 3-vector).
template <typename A = Array, typename M>
A numpy(M&& value) {
  using T = std::decay_t<M>;
  static_assert(T::ColsAtCompileTime == 1 || T::IsRowMajor, "row-major matrices only");
  T* heap = new T(std::forward<M>(value));
  nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<T*>(p); });
  if constexpr (T::ColsAtCompileTime == 1) {
    const std::size_t shape[1] = {static_cast<std::size_t>(heap->size())};
    return A(heap->data(), 1, shape, owner);
  } else {
    const std::size_t shape[2] = {static_cast<std::size_t>(heap->rows()),
                                  static_cast<std::size_t>(heap->cols())};
    return A(heap->data(), 2, shape, owner);
  }
}

// ``value`` as a finite vector of ``size`` entries (fixed-size V: its own). A float array of
// that shape is read as it is; anything else goes through footfall._checks.as_array, which
// converts it or raises the error that says what is wrong (its shape, a non-number).
template <typename V>
V finite_vector(nb::handle value, const std::string& name, Eigen::Index size) {
  V vector;
  if (!nb::try_cast(value, vector, false) || vector.size() != size) {
    nb::object checked = nb::module_::import_("footfall._checks")
                             .attr("as_array")(value, name, nb::make_tuple(size));
    vector = nb::cast<V>(checked);
  }
  if (!vector.allFinite()) {
    std::ostringstream message;
    message << name << " must be finite, got [" << vector.transpose() << "]";
    throw NonFinite(message.str());
  }
  return vector;
}

}  // namespace footfall
