// read_handles / select: handle files and region specs (docs/handles.md) with the reader the
// program uses (`sqe deform --handles`, `sqe select`), on a mesh given as arrays.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <sstream>

#include "array_like.h"
#include "arrays_out.h"
#include "bindings.h"
#include "mesh_arrays.h"
#include "sqe/errors.h"
#include "sqe/io/handle_regions.h"

namespace sqe::python {
namespace {

/// The rest mesh regions select from: tets as given, a triangle mesh in z = 0 as planar (as
/// `sqe select` and deform() see it), other triangle meshes as surfaces.
Mesh selection_mesh(const py::object& V, const py::object& F) {
  return deformable_mesh_from_arrays(V, F);
}

int handle_dimension(const Mesh& mesh, const std::optional<int>& dimension) {
  if (!dimension) return mesh.dimension();
  if (*dimension != 2 && *dimension != 3) throw InvalidArgument("dimension must be 2 or 3 (None: the mesh's)");
  return *dimension;
}

py::tuple handle_arrays(const HandleSet& handles) {
  return py::make_tuple(index_vector_out(handles.vertices), real_array_out(handles.positions));
}

}  // namespace

void bind_handles(py::module_& m) {
  m.def(
      "read_handles",
      [](const std::filesystem::path& path, const ArrayLike& V, const ArrayLike& F, const std::optional<int>& dimension) {
        const Mesh mesh = selection_mesh(V, F);
        return handle_arrays(read_handles(path.string(), mesh, handle_dimension(mesh, dimension)));
      },
      py::arg("path"), py::arg("V"), py::arg("F"), py::arg("dimension") = py::none(),
      "Reads a handle file (explicit 'index x y [z]' lines and region lines: fixed / moved / roi, see\n"
      "docs/handles.md) for the rest mesh V (N, 2 or 3), F (T, 3 or 4): (vertices (H,) int64, positions\n"
      "(H, d) float64), in the order the program uses them, ready for deform(V, F, vertices, positions).\n"
      "d: 2 for a planar mesh (z = 0), 3 for surfaces and tets; dimension=2 reads the pins of a surface.\n"
      "Raises sqe.ParseError 'FILE:LINE: ...' as `sqe deform --handles` does.");
  m.def(
      "select",
      [](const ArrayLike& V, const ArrayLike& F, const std::string& spec, const std::optional<int>& dimension) {
        const Mesh mesh = selection_mesh(V, F);
        std::istringstream in(spec);
        return handle_arrays(parse_handles(in, "SPEC '" + spec + "'", mesh, handle_dimension(mesh, dimension)));
      },
      py::arg("V"), py::arg("F"), py::arg("spec"), py::arg("dimension") = py::none(),
      "The vertices and targets a region spec selects, as `sqe select MESH SPEC` writes them:\n"
      "(vertices (H,) int64, positions (H, d) float64). spec: one or more lines of the handle-file\n"
      "grammar (docs/handles.md), e.g. 'fixed box 0 0 0.1 1' or 'moved sphere 1 1 0.2 translate 0 0.5'.\n"
      "Raises sqe.ParseError \"SPEC '...':LINE: ...\" for a spec the grammar refuses.");
}

}  // namespace sqe::python
