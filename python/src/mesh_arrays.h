#pragma once
// A Mesh from the arrays V (|V| x 2 or 3) and F (|T| x k) a Python user passes.
#include <vector>

#include "array_checks.h"
#include "sqe/mesh.h"

namespace sqe::python {

/// Copies V (real, N x 2 or N x 3) and F (integer, T x one of `simplex_sizes`, indices in [0, N)).
/// Throws InvalidArgument naming the array and the expected shape.
Mesh mesh_from_arrays(const py::handle& V, const py::handle& F, const std::vector<Eigen::Index>& simplex_sizes);

/// The mesh of V and F (triangles or tets) as the program reads a file: validated (messages name
/// "mesh"), a triangle mesh in z = 0 made planar (2 coordinates), so that mesh_kind_of tells
/// planar, surface and tets apart. Throws InvalidArgument (shapes) or MeshError (validation).
Mesh deformable_mesh_from_arrays(const py::handle& V, const py::handle& F);

}  // namespace sqe::python
