#include "array_checks.h"

#include <algorithm>
#include <cmath>

#include "sqe/errors.h"

namespace sqe::python {

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

py::array as_array(const py::handle& obj) {
  return py::module_::import("numpy").attr("asarray")(obj).cast<py::array>();
}

namespace {

bool is_integer(const py::array& a) { return a.dtype().kind() == 'i' || a.dtype().kind() == 'u'; }
bool is_real(const py::array& a) { return is_integer(a) || a.dtype().kind() == 'f'; }

[[noreturn]] void refuse(const std::string& name, const std::string& kind, const std::string& expected,
                         const std::string& got) {
  throw InvalidArgument(name + " must be " + kind + " array of shape " + expected + ", got " + got);
}

/// Refuses a wrong dtype or number of dimensions, a wrong extent in any fixed dimension.
void check_shape(const py::array& a, bool integer, const std::string& name, const std::string& expected,
                 const std::vector<Eigen::Index>& shape, const std::vector<Eigen::Index>& last_choices) {
  const std::string kind = integer ? "an integer" : "a real";
  if (integer ? !is_integer(a) : !is_real(a))
    refuse(name, kind, expected, "an array of dtype " + py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != static_cast<py::ssize_t>(shape.size())) refuse(name, kind, expected, shape_string(a));
  for (size_t i = 0; i < shape.size(); ++i) {
    const bool last = i + 1 == shape.size();
    if (last && !last_choices.empty()) {
      if (std::find(last_choices.begin(), last_choices.end(), a.shape(i)) == last_choices.end())
        refuse(name, kind, expected, shape_string(a));
    } else if (shape[i] >= 0 && a.shape(i) != shape[i]) {
      refuse(name, kind, expected, shape_string(a));
    }
  }
}

void check_indices(const py::array_t<long long, py::array::c_style | py::array::forcecast>& a, const std::string& name,
                   Eigen::Index limit) {
  const long long* p = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (p[i] < 0 || p[i] >= limit)
      throw InvalidArgument(name + ": index " + std::to_string(p[i]) + " at position " + std::to_string(i) +
                            " is out of range [0, " + std::to_string(limit) + ")");
}

}  // namespace

Eigen::MatrixXd real_matrix(const py::handle& obj, const std::string& name, const std::string& expected,
                            Eigen::Index rows, const std::vector<Eigen::Index>& cols) {
  const py::array a = as_array(obj);
  check_shape(a, false, name, expected, {rows, -1}, cols);
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMajor> view(d.data(), d.shape(0), d.shape(1));
  if (!view.allFinite()) throw InvalidArgument(name + " has a NaN or infinite entry");
  return view;
}

Eigen::MatrixXi index_matrix(const py::handle& obj, const std::string& name, const std::string& expected,
                             const std::vector<Eigen::Index>& cols, Eigen::Index limit) {
  const py::array a = as_array(obj);
  check_shape(a, true, name, expected, {-1, -1}, cols);
  const auto d = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  check_indices(d, name, limit);
  using RowMajor = Eigen::Matrix<long long, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMajor> view(d.data(), d.shape(0), d.shape(1));
  return view.cast<int>();
}

std::vector<Index> index_vector(const py::handle& obj, const std::string& name, const std::string& expected,
                                Eigen::Index rows, Eigen::Index limit) {
  const py::array a = as_array(obj);
  check_shape(a, true, name, expected, {rows}, {});
  const auto d = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  check_indices(d, name, limit);
  return std::vector<Index>(d.data(), d.data() + d.size());
}

py::array_t<double, py::array::c_style> real_array(const py::handle& obj, const std::string& name,
                                                   const std::string& expected, const std::vector<Eigen::Index>& shape) {
  const py::array a = as_array(obj);
  check_shape(a, false, name, expected, shape, {});
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  const double* p = d.data();
  for (py::ssize_t i = 0; i < d.size(); ++i)
    if (!std::isfinite(p[i])) throw InvalidArgument(name + " has a NaN or infinite entry");
  return d;
}

}  // namespace sqe::python
