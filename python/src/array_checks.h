#pragma once
// numpy arrays in: dtype and shape checks whose messages name the argument, the expected shape
// and what was given ("F must be an integer array of shape (T, 3), got (10, 4)"), then one copy
// into the Eigen matrix the library keeps (Mesh and HandleSet own their matrices).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sqe/types.h"

namespace sqe::python {

namespace py = pybind11;

/// "(10, 4)": the shape of `a` as numpy prints it.
std::string shape_string(const py::array& a);

/// Any array-like as a numpy array (numpy.asarray: lists are accepted too).
py::array as_array(const py::handle& obj);

/// A real (float or integer dtype) 2D array with `rows` rows (-1: any) and one of `cols` columns,
/// as a column-major copy. `expected` is the shape the message states, e.g. "(N, 2) or (N, 3)".
/// Throws InvalidArgument otherwise.
Eigen::MatrixXd real_matrix(const py::handle& obj, const std::string& name, const std::string& expected,
                            Eigen::Index rows, const std::vector<Eigen::Index>& cols);

/// An integer 2D array (T x one of `cols`) with every entry in [0, limit).   Throws InvalidArgument.
Eigen::MatrixXi index_matrix(const py::handle& obj, const std::string& name, const std::string& expected,
                             const std::vector<Eigen::Index>& cols, Eigen::Index limit);

/// An integer 1D array (rows entries, -1: any) with entries in [0, limit).  Throws InvalidArgument.
std::vector<Index> index_vector(const py::handle& obj, const std::string& name, const std::string& expected,
                                Eigen::Index rows, Eigen::Index limit);

/// A real array of exactly `shape` (-1: any extent) as a C-contiguous float64 array (no copy when
/// it is one already). Throws InvalidArgument.
py::array_t<double, py::array::c_style> real_array(const py::handle& obj, const std::string& name,
                                                   const std::string& expected, const std::vector<Eigen::Index>& shape);

}  // namespace sqe::python
