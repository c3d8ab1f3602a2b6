#include <algorithm>
#include <charconv>
#include <filesystem>
#include <functional>
#include <locale>
#include <ostream>
#include <type_traits>

#include "sqe/boundary_surface.h"
#include "sqe/io/atomic_file.h"
#include "sqe/io/file_names.h"
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"

namespace sqe {
namespace {

/// A number written as `out << value` writes it (for a double: %.{precision}g, the streams here
/// are in the classic locale with the default float format) through std::to_chars, which
/// formats several times faster than the stream's locale machinery: the same bytes.
template <class T>
struct Formatted {
  T value;
};
template <class T>
Formatted<T> formatted(T value) {
  return {value};
}

template <class T>
std::ostream& operator<<(std::ostream& out, Formatted<T> number) {
  char text[64];
  std::to_chars_result written;
  if constexpr (std::is_floating_point_v<T>) {
    if ((out.flags() & std::ios_base::floatfield) != std::ios_base::fmtflags{} || out.getloc() != std::locale::classic())
      return out << number.value;
    written = std::to_chars(text, text + sizeof text, number.value, std::chars_format::general,
                            static_cast<int>(out.precision()));
  } else {
    if (out.getloc() != std::locale::classic()) return out << number.value;
    written = std::to_chars(text, text + sizeof text, number.value);
  }
  if (written.ec != std::errc()) return out << number.value;
  return out.write(text, written.ptr - text);
}

void check_fields(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields) {
  for (const auto& f : fields)
    if (f.values.size() != mesh.element_count())
      throw InvalidArgument(path + ": field '" + f.name + "' has " + std::to_string(f.values.size()) +
                            " values for " + std::to_string(mesh.element_count()) + " elements");
}

/// What a surface format (OBJ, OFF, PLY) writes: a triangle mesh as it is; a tet mesh as its
/// boundary surface, with each face carrying the field values of its tet.
struct SurfaceToWrite {
  const Mesh* input = nullptr;
  BoundarySurface boundary;  // tet meshes only
  std::vector<ElementField> fields;
  const Mesh& mesh() const { return input->is_tetrahedral() ? boundary.surface : *input; }
};

SurfaceToWrite surface_to_write(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields) {
  check_fields(path, mesh, fields);
  SurfaceToWrite out;
  out.input = &mesh;
  if (mesh.is_tetrahedral()) {
    out.boundary = boundary_surface(mesh);
    for (const auto& f : fields) out.fields.push_back({f.name, per_boundary_face(out.boundary, f.values)});
  } else if (mesh.simplex_size() == 3) {
    out.fields = fields;
  } else {
    throw InvalidArgument(path + ": this format stores triangle meshes (or the boundary of tet meshes) only");
  }
  return out;
}

bool has_uv(const Mesh& mesh) { return mesh.uv.rows() == mesh.vertex_count() && mesh.uv.cols() == 2 && mesh.uv.rows() > 0; }

/// Formats without texture coordinates refuse a mesh that has them, unless told to drop them.
void check_uv_storable(const std::string& path, const Mesh& mesh, UnstorableUv uv, const char* format) {
  if (uv == UnstorableUv::refuse && has_uv(mesh))
    throw InvalidArgument(path + ": " + format +
                          " cannot store the mesh's texture coordinates (uv); write .obj, .ply or .vtk to keep them");
}

void write_position(std::ostream& out, const Mesh& mesh, Index v) {
  for (int a = 0; a < 3; ++a) out << (a ? " " : "") << formatted(a < mesh.dimension() ? mesh.vertices(v, a) : 0.0);
}

/// "written by sqe", plus ", run ID" when the files' run has been named: the header line that
/// pairs a mesh with its report.
std::string written_by(const OutputFiles* files) {
  return files && !files->run_id().empty() ? "written by sqe, run " + files->run_id() : "written by sqe";
}

/// Writes through `files` (committed by the caller) or, without, as one atomic file.
void emit(OutputFiles* files, const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (files) files->write(path, write);
  else write_file_atomically(path, write);
}

void obj(OutputFiles* files, const std::string& path, const Mesh& input) {
  const SurfaceToWrite surface = surface_to_write(path, input, {});
  const Mesh& mesh = surface.mesh();
  const bool with_uv = has_uv(mesh);
  emit(files, path, [&](std::ostream& out) {
    out << "# " << written_by(files) << "\n";
    for (Index v = 0; v < mesh.vertex_count(); ++v) {
      out << "v ";
      write_position(out, mesh, v);
      out << "\n";
    }
    if (with_uv)
      for (Index v = 0; v < mesh.vertex_count(); ++v) out << "vt " << formatted(mesh.uv(v, 0)) << " " << formatted(mesh.uv(v, 1)) << "\n";
    for (Index t = 0; t < mesh.element_count(); ++t) {
      out << "f";
      for (int a = 0; a < 3; ++a) {
        const Index v = mesh.elements(t, a) + 1;
        out << " " << formatted(v);
        if (with_uv) out << "/" << formatted(v);
      }
      out << "\n";
    }
  });
}

void off(OutputFiles* files, const std::string& path, const Mesh& input, UnstorableUv uv) {
  const SurfaceToWrite surface = surface_to_write(path, input, {});
  const Mesh& mesh = surface.mesh();
  check_uv_storable(path, mesh, uv, "OFF");
  emit(files, path, [&](std::ostream& out) {
    out << "OFF\n";
    if (files && !files->run_id().empty()) out << "# " << written_by(files) << "\n";
    out << mesh.vertex_count() << " " << mesh.element_count() << " 0\n";
    for (Index v = 0; v < mesh.vertex_count(); ++v) {
      write_position(out, mesh, v);
      out << "\n";
    }
    for (Index t = 0; t < mesh.element_count(); ++t)
      out << "3 " << formatted(mesh.elements(t, 0)) << " " << formatted(mesh.elements(t, 1)) << " "
          << formatted(mesh.elements(t, 2)) << "\n";
  });
}

void ply(OutputFiles* files, const std::string& path, const Mesh& input, const std::vector<ElementField>& fields) {
  const SurfaceToWrite surface = surface_to_write(path, input, fields);
  const Mesh& mesh = surface.mesh();
  const std::vector<ElementField>& face_fields = surface.fields;
  const bool with_uv = has_uv(mesh);
  emit(files, path, [&](std::ostream& out) {
    out << "ply\nformat ascii 1.0\ncomment " << written_by(files) << "\nelement vertex " << mesh.vertex_count()
        << "\nproperty double x\nproperty double y\nproperty double z\n";
    if (with_uv) out << "property double u\nproperty double v\n";
    out << "element face " << mesh.element_count() << "\nproperty list uchar int vertex_indices\n";
    for (const auto& f : face_fields) out << "property double " << f.name << "\n";
    out << "end_header\n";
    for (Index v = 0; v < mesh.vertex_count(); ++v) {
      write_position(out, mesh, v);
      if (with_uv) out << " " << formatted(mesh.uv(v, 0)) << " " << formatted(mesh.uv(v, 1));
      out << "\n";
    }
    for (Index t = 0; t < mesh.element_count(); ++t) {
      out << "3 " << formatted(mesh.elements(t, 0)) << " " << formatted(mesh.elements(t, 1)) << " "
          << formatted(mesh.elements(t, 2));
      for (const auto& f : face_fields) out << " " << formatted(f.values(t));
      out << "\n";
    }
  });
}

void medit(OutputFiles* files, const std::string& path, const Mesh& mesh, UnstorableUv uv) {
  check_uv_storable(path, mesh, uv, "Medit");
  emit(files, path, [&](std::ostream& out) {
    const int dim = mesh.is_tetrahedral() ? 3 : std::max(2, mesh.dimension());
    if (files && !files->run_id().empty()) out << "# " << written_by(files) << "\n";
    out << "MeshVersionFormatted 2\nDimension " << dim << "\nVertices\n" << mesh.vertex_count() << "\n";
    for (Index v = 0; v < mesh.vertex_count(); ++v) {
      for (int a = 0; a < dim; ++a) out << formatted(a < mesh.dimension() ? mesh.vertices(v, a) : 0.0) << " ";
      out << "0\n";
    }
    out << (mesh.is_tetrahedral() ? "Tetrahedra\n" : "Triangles\n") << mesh.element_count() << "\n";
    for (Index t = 0; t < mesh.element_count(); ++t) {
      for (int a = 0; a < mesh.simplex_size(); ++a) out << formatted(mesh.elements(t, a) + 1) << " ";
      out << "0\n";
    }
    out << "End\n";
  });
}

void vtk(OutputFiles* files, const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields) {
  check_fields(path, mesh, cell_fields);
  emit(files, path, [&](std::ostream& out) {
    const int k = mesh.simplex_size();
    out << "# vtk DataFile Version 3.0\n" << written_by(files) << "\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS "
        << mesh.vertex_count() << " double\n";
    for (Index v = 0; v < mesh.vertex_count(); ++v) {
      write_position(out, mesh, v);
      out << "\n";
    }
    out << "CELLS " << mesh.element_count() << " " << mesh.element_count() * (k + 1) << "\n";
    for (Index t = 0; t < mesh.element_count(); ++t) {
      out << k;
      for (int a = 0; a < k; ++a) out << " " << formatted(mesh.elements(t, a));
      out << "\n";
    }
    out << "CELL_TYPES " << mesh.element_count() << "\n";
    for (Index t = 0; t < mesh.element_count(); ++t) out << (k == 4 ? 10 : 5) << "\n";  // VTK_TETRA, VTK_TRIANGLE
    if (has_uv(mesh)) {  // a FIELD array: meshio's legacy reader refuses TEXTURE_COORDINATES
      out << "POINT_DATA " << mesh.vertex_count() << "\nFIELD FieldData 1\nuv 2 " << mesh.vertex_count() << " double\n";
      for (Index v = 0; v < mesh.vertex_count(); ++v) out << formatted(mesh.uv(v, 0)) << " " << formatted(mesh.uv(v, 1)) << "\n";
    }
    if (!cell_fields.empty()) out << "CELL_DATA " << mesh.element_count() << "\n";
    for (const auto& f : cell_fields) {
      out << "SCALARS " << f.name << " double 1\nLOOKUP_TABLE default\n";
      for (Index t = 0; t < mesh.element_count(); ++t) out << formatted(f.values(t)) << "\n";
    }
  });
}

void dispatch(OutputFiles* files, const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields,
              UnstorableUv uv) {
  check_mesh_output_format(path);
  const std::string ext = lowercase_extension(path);
  if (ext == "obj") obj(files, path, mesh);
  else if (ext == "off") off(files, path, mesh, uv);
  else if (ext == "ply") ply(files, path, mesh, fields);
  else if (ext == "mesh") medit(files, path, mesh, uv);
  else vtk(files, path, mesh, fields);
}

}  // namespace

void write_obj(const std::string& path, const Mesh& mesh) { obj(nullptr, path, mesh); }
void write_off(const std::string& path, const Mesh& mesh, UnstorableUv uv) { off(nullptr, path, mesh, uv); }
void write_ply(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& face_fields) {
  ply(nullptr, path, mesh, face_fields);
}
void write_medit(const std::string& path, const Mesh& mesh, UnstorableUv uv) { medit(nullptr, path, mesh, uv); }
void write_vtk(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields) {
  vtk(nullptr, path, mesh, cell_fields);
}

void check_mesh_output_format(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext != "obj" && ext != "off" && ext != "ply" && ext != "mesh" && ext != "vtk")
    throw InvalidArgument(path + ": " + (ext.empty() ? std::string("no extension") : "unknown output format '." + ext + "'") +
                          " (known: .obj .off .ply .mesh .vtk)");
}

void write_mesh(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields, UnstorableUv uv) {
  dispatch(nullptr, path, mesh, fields, uv);
}

void write_mesh(OutputFiles& files, const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields,
                UnstorableUv uv) {
  dispatch(&files, path, mesh, fields, uv);
}

}  // namespace sqe
