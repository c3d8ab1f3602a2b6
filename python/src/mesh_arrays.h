#pragma once
// A Mesh from the arrays V (|V| x 2 or 3) and F (|T| x k) a Python user passes.
#include <vector>

#include "array_checks.h"
#include "sqe/mesh.h"

namespace sqe::python {

/// Copies V (real, N x 2 or N x 3) and F (integer, T x one of `simplex_sizes`, indices in [0, N)).
/// Throws InvalidArgument naming the array and the expected shape.
Mesh mesh_from_arrays(const py::handle& V, const py::handle& F, const std::vector<Eigen::Index>& simplex_sizes);

}  // namespace sqe::python
