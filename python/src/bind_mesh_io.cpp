// read_mesh / write_mesh: every format the program reads and writes. read_mesh returns one type,
// MeshData, whatever the file holds (triangles or tets, texture coordinates or not).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include "array_checks.h"
#include "array_like.h"
#include "arrays_out.h"
#include "bindings.h"
#include "mesh_arrays.h"
#include "sqe/io/mesh_io.h"

namespace sqe::python {

namespace {

/// What read_mesh read: the arrays and the reader's notes.
struct MeshData {
  py::array_t<double> V;
  py::array_t<std::int64_t> F;
  py::object uv = py::none();
  std::string element_type;  // "triangles" or "tetrahedra"
  std::vector<std::string> notes;
};

/// MeshData of arrays a user holds (checked as every call checks them).
MeshData mesh_data(const ArrayLike& V, const ArrayLike& F, const OptionalArrayLike& uv) {
  Mesh mesh = mesh_from_arrays(V, F, {3, 4});
  MeshData data;
  data.V = real_array_out(mesh.vertices);
  data.F = index_array_out(mesh.elements);
  if (!uv.is_none()) data.uv = real_array_out(real_matrix(uv, "uv", "(N, 2)", mesh.vertex_count(), {2}));
  data.element_type = mesh.is_tetrahedral() ? "tetrahedra" : "triangles";
  return data;
}

MeshData read_mesh_data(const std::filesystem::path& path, bool triangulate) {
  ReadOptions options;
  options.triangulate_polygons = triangulate;
  const ReadResult read = read_mesh(path.string(), options);
  MeshData data;
  data.V = real_array_out(read.mesh.vertices);
  data.F = index_array_out(read.mesh.elements);
  if (read.mesh.uv.rows() > 0) data.uv = real_array_out(read.mesh.uv);
  data.element_type = read.mesh.is_tetrahedral() ? "tetrahedra" : "triangles";
  data.notes = read.notes;
  return data;
}

}  // namespace

void bind_mesh_io(py::module_& m) {
  py::class_<MeshData>(m, "MeshData",
                       "What read_mesh read. V: (N, 2) or (N, 3) float64; F: (T, 3) triangles or (T, 4) tets, int64,\n"
                       "0-based; uv: (N, 2) float64 texture coordinates, or None; element_type: 'triangles' or\n"
                       "'tetrahedra'; notes: what the reader changed or ignored. Unpacks as V, F = read_mesh(path)\n"
                       "whatever the file holds (all arrays C-contiguous).")
      .def(py::init(&mesh_data), py::arg("V"), py::arg("F"), py::arg("uv") = py::none(),
           "From arrays: V (N, 2 or 3), F (T, 3 or 4) integer, uv (N, 2) or None; copied.")
      .def_readonly("V", &MeshData::V)
      .def_readonly("F", &MeshData::F)
      .def_readonly("uv", &MeshData::uv)
      .def_readonly("element_type", &MeshData::element_type)
      .def_readonly("notes", &MeshData::notes)
      .def("__len__", [](const MeshData&) { return 2; })
      .def("__iter__", [](const MeshData& d) { return py::iter(py::make_tuple(d.V, d.F)); })
      .def("__getitem__", [](const MeshData& d, int i) -> py::object {
        if (i == 0 || i == -2) return d.V;
        if (i == 1 || i == -1) return d.F;
        throw py::index_error("MeshData unpacks as (V, F); uv is read_mesh(...).uv");
      })
      .def("__repr__", [](const MeshData& d) {
        return "MeshData(V: (" + std::to_string(d.V.shape(0)) + ", " + std::to_string(d.V.shape(1)) + "), F: (" +
               std::to_string(d.F.shape(0)) + ", " + std::to_string(d.F.shape(1)) + ") " + d.element_type +
               (d.uv.is_none() ? "" : ", uv") + ")";
      });
  m.def("read_mesh", &read_mesh_data, py::arg("path"), py::arg("triangulate") = false,
        "Reads a mesh (.obj .off .ply .mesh .node/.ele .msh) as one MeshData whatever the file holds:\n"
        "V, F = read_mesh(path), or mesh = read_mesh(path) with mesh.V (N, 2 or 3) float64, mesh.F (T, 3 or 4)\n"
        "int64, mesh.uv (N, 2) or None, mesh.element_type, mesh.notes. (Up to 0.1.0 a file with texture\n"
        "coordinates gave a 3-tuple (V, F, uv): write read_mesh(path).uv.) triangulate: fan-split convex\n"
        "polygons. Raises sqe.ParseError naming the file and line.");
  m.def(
      "write_mesh",
      [](const std::filesystem::path& path, const ArrayLike& V, const ArrayLike& F, const OptionalArrayLike& uv,
         const std::map<std::string, ArrayLike>& fields) {
        Mesh mesh = mesh_from_arrays(V, F, {3, 4});
        if (!uv.is_none()) mesh.uv = real_matrix(uv, "uv", "(N, 2)", mesh.vertex_count(), {2});
        std::vector<ElementField> element_fields;
        for (const auto& [name, values] : fields)
          element_fields.push_back({name, real_matrix(py::module_::import("numpy").attr("reshape")(values, py::make_tuple(-1, 1)),
                                                      "field '" + name + "'", "(T,)", mesh.element_count(), {1})
                                              .col(0)});
        write_mesh(path.string(), mesh, element_fields);
      },
      py::arg("path"), py::arg("V"), py::arg("F"), py::arg("uv") = py::none(),
      py::arg("fields") = std::map<std::string, ArrayLike>(),
      "Writes a mesh atomically, format by extension (.obj .off .ply .mesh .vtk). `fields`: per-element\n"
      "arrays by name, written to PLY and VTK. Coordinates are printed with 17 significant digits:\n"
      "reading the file back gives the same doubles.");
}

}  // namespace sqe::python
