#include "mesh_arrays.h"

#include "sqe/errors.h"
#include "sqe/mesh_validation.h"

namespace sqe::python {

Mesh mesh_from_arrays(const py::handle& V, const py::handle& F, const std::vector<Eigen::Index>& simplex_sizes) {
  Mesh mesh;
  mesh.vertices = real_matrix(V, "V", "(N, 2) or (N, 3)", -1, {2, 3});
  std::string expected;
  for (size_t i = 0; i < simplex_sizes.size(); ++i)
    expected += (i ? " or " : "") + std::string("(T, ") + std::to_string(simplex_sizes[i]) + ")";
  mesh.elements = index_matrix(F, "F", expected, simplex_sizes, mesh.vertex_count());
  return mesh;
}

Mesh deformable_mesh_from_arrays(const py::handle& V, const py::handle& F) {
  Mesh mesh = mesh_from_arrays(V, F, {3, 4});
  validate_mesh(mesh, "mesh");
  return planar_if_flat(std::move(mesh));
}

}  // namespace sqe::python
