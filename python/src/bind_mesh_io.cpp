// read_mesh / write_mesh: every format the program reads and writes.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "array_checks.h"
#include "bindings.h"
#include "mesh_arrays.h"
#include "sqe/io/mesh_io.h"

namespace sqe::python {

void bind_mesh_io(py::module_& m) {
  m.def(
      "read_mesh",
      [](const std::string& path, bool triangulate) -> py::tuple {
        ReadOptions options;
        options.triangulate_polygons = triangulate;
        ReadResult read = read_mesh(path, options);
        Mesh& mesh = read.mesh;
        if (mesh.uv.rows() > 0)
          return py::make_tuple(std::move(mesh.vertices), std::move(mesh.elements), std::move(mesh.uv));
        return py::make_tuple(std::move(mesh.vertices), std::move(mesh.elements));
      },
      py::arg("path"), py::arg("triangulate") = false,
      "Reads a mesh (.obj .off .ply .mesh .node/.ele .msh): (V, F), or (V, F, uv) when the file has\n"
      "texture coordinates. V: |V| x 2 or 3 float64, F: |T| x 3 or 4 int32 (0-based).\n"
      "Raises sqe.ParseError naming the file and line.");
  m.def(
      "write_mesh",
      [](const std::string& path, const py::object& V, const py::object& F, const py::object& uv,
         const std::map<std::string, py::object>& fields) {
        Mesh mesh = mesh_from_arrays(V, F, {3, 4});
        if (!uv.is_none()) mesh.uv = real_matrix(uv, "uv", "(N, 2)", mesh.vertex_count(), {2});
        std::vector<ElementField> element_fields;
        for (const auto& [name, values] : fields)
          element_fields.push_back({name, real_matrix(py::module_::import("numpy").attr("reshape")(values, py::make_tuple(-1, 1)),
                                                      "field '" + name + "'", "(T,)", mesh.element_count(), {1})
                                              .col(0)});
        write_mesh(path, mesh, element_fields);
      },
      py::arg("path"), py::arg("V"), py::arg("F"), py::arg("uv") = py::none(),
      py::arg("fields") = std::map<std::string, py::object>(),
      "Writes a mesh atomically, format by extension (.obj .off .ply .mesh .vtk). `fields`: per-element\n"
      "arrays by name, written to PLY and VTK. Coordinates are printed with 17 significant digits:\n"
      "reading the file back gives the same doubles.");
}

}  // namespace sqe::python
