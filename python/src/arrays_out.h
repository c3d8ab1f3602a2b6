#pragma once
// numpy arrays out: every array a call returns is a fresh C-contiguous array, float64 for reals
// and int64 for indices (numpy's default integer), whatever the library's Eigen layout.
#include <pybind11/numpy.h>

#include <Eigen/Core>
#include <vector>

#include "sqe/types.h"

namespace sqe::python {

namespace py = pybind11;

/// rows x cols float64, C order.
py::array_t<double> real_array_out(const Eigen::MatrixXd& m);
/// (n,) float64.
py::array_t<double> real_vector_out(const Eigen::VectorXd& v);
/// rows x cols int64, C order.
py::array_t<std::int64_t> index_array_out(const Eigen::MatrixXi& m);
/// (n,) int64.
py::array_t<std::int64_t> index_vector_out(const std::vector<Index>& v);

}  // namespace sqe::python
