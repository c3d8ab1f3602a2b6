#include "arrays_out.h"

namespace sqe::python {

namespace {

template <typename Out, typename Matrix>
py::array_t<Out> c_order_copy(const Matrix& m) {
  py::array_t<Out> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto view = out.template mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) view(i, j) = static_cast<Out>(m(i, j));
  return out;
}

}  // namespace

py::array_t<double> real_array_out(const Eigen::MatrixXd& m) { return c_order_copy<double>(m); }

py::array_t<double> real_vector_out(const Eigen::VectorXd& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

py::array_t<std::int64_t> index_array_out(const Eigen::MatrixXi& m) { return c_order_copy<std::int64_t>(m); }

py::array_t<std::int64_t> index_vector_out(const std::vector<Index>& v) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

}  // namespace sqe::python
