// The library's generated meshes (sqe/mesh_generators.h) as (V, F) pairs: test and example input.
#include "arrays_out.h"
#include "bindings.h"
#include "sqe/mesh_generators.h"

namespace sqe::python {

namespace {
/// (V float64, F int64), C-contiguous.
py::tuple arrays(const Mesh& mesh) { return py::make_tuple(real_array_out(mesh.vertices), index_array_out(mesh.elements)); }
}  // namespace

void bind_generators(py::module_& m) {
  m.def("planar_grid", [](int nx, int ny, double width, double height) { return arrays(planar_grid(nx, ny, width, height)); },
        py::arg("nx"), py::arg("ny"), py::arg("width") = 1.0, py::arg("height") = 1.0,
        "[0, width] x [0, height], nx x ny cells of two CCW triangles: (V N x 2, F T x 3)");
  m.def("tet_box", [](int nx, int ny, int nz, double sx, double sy, double sz) {
          return arrays(tet_box(nx, ny, nz, sx, sy, sz));
        },
        py::arg("nx"), py::arg("ny"), py::arg("nz"), py::arg("sx") = 1.0, py::arg("sy") = 1.0, py::arg("sz") = 1.0,
        "[0, sx] x [0, sy] x [0, sz], six positive tets per cube: (V N x 3, F T x 4)");
  m.def("torus", [](int nu, int nv, double R, double r) { return arrays(torus(nu, nv, R, r)); }, py::arg("nu"),
        py::arg("nv"), py::arg("R") = 1.0, py::arg("r") = 0.4, "closed torus, outward normals: (V, F)");
  m.def("uv_sphere", [](int rings, int segments, double radius) { return arrays(uv_sphere(rings, segments, radius)); },
        py::arg("rings"), py::arg("segments"), py::arg("radius") = 1.0, "closed UV sphere: (V, F)");
  m.def("curved_patch", [](int n, double curvature) { return arrays(curved_patch(n, curvature)); }, py::arg("n"),
        py::arg("curvature"), "[-1, 1]^2 lifted onto z = curvature (x^2 + y^2), a disk: (V, F)");
}

}  // namespace sqe::python
