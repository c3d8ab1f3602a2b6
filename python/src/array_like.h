#pragma once
// Arguments as signatures show them: ArrayLike ("numpy.typing.ArrayLike") and OptionalArrayLike
// ("Optional[numpy.typing.ArrayLike]") are Python objects (anything numpy converts, checked by
// array_checks.h with messages naming the argument), ProgressArg a progress callable or None; so
// help(sqe.deform) says what to pass instead of "object". The shapes are in the docstrings.
#include <pybind11/pybind11.h>

namespace sqe::python {

namespace py = pybind11;

class ArrayLike : public py::object {
 public:
  ArrayLike() = default;
  explicit ArrayLike(py::object o) : py::object(std::move(o)) {}
};

class OptionalArrayLike : public py::object {
 public:
  OptionalArrayLike() : py::object(py::none()) {}
  explicit OptionalArrayLike(py::object o) : py::object(std::move(o)) {}
};

/// None or a callable taking the progress dict (progress_bridge.h).
class ProgressArg : public py::object {
 public:
  ProgressArg() : py::object(py::none()) {}
  explicit ProgressArg(py::object o) : py::object(std::move(o)) {}
};

}  // namespace sqe::python

namespace pybind11::detail {

template <typename Wrapper>
struct any_object_caster {
  bool load(handle src, bool) {
    if (!src) return false;
    value = Wrapper(reinterpret_borrow<object>(src));
    return true;
  }
  static handle cast(const Wrapper& src, return_value_policy, handle) { return src.inc_ref(); }
  Wrapper value;
  operator Wrapper&() { return value; }
  operator Wrapper&&() && { return std::move(value); }
  template <typename T>
  using cast_op_type = movable_cast_op_type<T>;
};

template <>
struct type_caster<sqe::python::ArrayLike> : any_object_caster<sqe::python::ArrayLike> {
  static constexpr auto name = const_name("numpy.typing.ArrayLike");
};

template <>
struct type_caster<sqe::python::OptionalArrayLike> : any_object_caster<sqe::python::OptionalArrayLike> {
  static constexpr auto name = const_name("Optional[numpy.typing.ArrayLike]");
};

template <>
struct type_caster<sqe::python::ProgressArg> : any_object_caster<sqe::python::ProgressArg> {
  static constexpr auto name = const_name("Optional[Callable[[dict], Optional[bool]]]");
};

}  // namespace pybind11::detail
