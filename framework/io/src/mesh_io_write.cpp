#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <functional>
#include <locale>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

/// Lines of text formatted into memory, in parallel over blocks of lines, and written in order:
/// the bytes of `out << ...` line by line when the stream is in the classic locale with the
/// default float format (what the writers here set up), without the stream's per-call cost.
class LineBlocks {
 public:
  /// Whether `out` formats numbers as append() does; else the caller writes through the stream.
  static bool formats_like(const std::ostream& out) {
    return (out.flags() & std::ios_base::floatfield) == std::ios_base::fmtflags{} && out.getloc() == std::locale::classic();
  }

  explicit LineBlocks(const std::ostream& out) : precision_(static_cast<int>(out.precision())) {}

  /// Writes lines [0, count) to `out`, line(i, text) appending line i (with its newline) to text.
  template <class Line>
  void write(std::ostream& out, Index count, const Line& line) const {
    constexpr Index kBlock = 4096, kBlocksAtOnce = 16;  // lines per block; blocks formatted before a write
    std::vector<std::string> blocks(static_cast<size_t>(kBlocksAtOnce));
    for (Index first = 0; first < count; first += kBlock * kBlocksAtOnce) {
      const Index blocks_now = std::min(kBlocksAtOnce, (count - first + kBlock - 1) / kBlock);
      tbb::parallel_for(tbb::blocked_range<Index>(0, blocks_now, 1), [&](const tbb::blocked_range<Index>& range) {
        for (Index b = range.begin(); b != range.end(); ++b) {
          std::string& text = blocks[static_cast<size_t>(b)];
          text.clear();
          const Index begin = first + b * kBlock, end = std::min(count, begin + kBlock);
          for (Index i = begin; i < end; ++i) line(i, text);
        }
      });
      for (Index b = 0; b < blocks_now; ++b) out.write(blocks[static_cast<size_t>(b)].data(), static_cast<std::streamsize>(blocks[static_cast<size_t>(b)].size()));
    }
  }

  /// Appends `value` as the stream would write it (%.{precision}g for a double).
  template <class T>
  void append(std::string& text, T value) const {
    char digits[64];
    std::to_chars_result written;
    if constexpr (std::is_floating_point_v<T>)
      written = std::to_chars(digits, digits + sizeof digits, value, std::chars_format::general, precision_);
    else
      written = std::to_chars(digits, digits + sizeof digits, value);
    text.append(digits, written.ptr);
  }

 private:
  int precision_;
};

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
                          " cannot store the mesh's texture coordinates (uv); write .obj, .ply, .vtk or .vtu to keep them");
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
    if (LineBlocks::formats_like(out)) {
      const LineBlocks lines(out);
      lines.write(out, mesh.vertex_count(), [&](Index v, std::string& text) {
        text += "v ";
        for (int a = 0; a < 3; ++a) {
          if (a) text += ' ';
          lines.append(text, a < mesh.dimension() ? mesh.vertices(v, a) : 0.0);
        }
        text += '\n';
      });
      if (with_uv)
        lines.write(out, mesh.vertex_count(), [&](Index v, std::string& text) {
          text += "vt ";
          lines.append(text, mesh.uv(v, 0));
          text += ' ';
          lines.append(text, mesh.uv(v, 1));
          text += '\n';
        });
      lines.write(out, mesh.element_count(), [&](Index t, std::string& text) {
        text += 'f';
        for (int a = 0; a < 3; ++a) {
          const Index v = mesh.elements(t, a) + 1;
          text += ' ';
          lines.append(text, v);
          if (with_uv) {
            text += '/';
            lines.append(text, v);
          }
        }
        text += '\n';
      });
      return;
    }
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

void stl(OutputFiles* files, const std::string& path, const Mesh& input, UnstorableUv uv) {
  const SurfaceToWrite surface = surface_to_write(path, input, {});
  const Mesh& mesh = surface.mesh();
  check_uv_storable(path, mesh, uv, "STL");
  emit(files, path, [&](std::ostream& out) {
    out << "solid " << written_by(files) << "\n";
    for (Index t = 0; t < mesh.element_count(); ++t) {
      Eigen::Vector3d corner[3];
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) corner[a](c) = c < mesh.dimension() ? mesh.vertices(mesh.elements(t, a), c) : 0.0;
      Eigen::Vector3d normal = (corner[1] - corner[0]).cross(corner[2] - corner[0]);
      if (normal.norm() > 0.0) normal.normalize();
      out << "facet normal " << formatted(normal(0)) << " " << formatted(normal(1)) << " " << formatted(normal(2))
          << "\nouter loop\n";
      for (const auto& p : corner) out << "vertex " << formatted(p(0)) << " " << formatted(p(1)) << " " << formatted(p(2)) << "\n";
      out << "endloop\nendfacet\n";
    }
    out << "endsolid\n";
  });
}

void check_point_fields(const std::string& path, const Mesh& mesh, const std::vector<PointField>& fields) {
  for (const auto& f : fields)
    if (f.values.rows() != mesh.vertex_count() || f.values.cols() < 1)
      throw InvalidArgument(path + ": point field '" + f.name + "' has " + std::to_string(f.values.rows()) + " x " +
                            std::to_string(f.values.cols()) + " values for " + std::to_string(mesh.vertex_count()) +
                            " vertices");
}

void write_row(std::ostream& out, const Eigen::MatrixXd& values, Index r) {
  for (Index c = 0; c < values.cols(); ++c) out << (c ? " " : "") << formatted(values(r, c));
  out << "\n";
}

void vtk(OutputFiles* files, const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields,
         const std::vector<PointField>& point_fields) {
  check_fields(path, mesh, cell_fields);
  check_point_fields(path, mesh, point_fields);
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
    if (has_uv(mesh) || !point_fields.empty()) out << "POINT_DATA " << mesh.vertex_count() << "\n";
    if (has_uv(mesh)) {
      out << "TEXTURE_COORDINATES uv 2 double\n";
      for (Index v = 0; v < mesh.vertex_count(); ++v) write_row(out, mesh.uv, v);
    }
    std::vector<const PointField*> others;  // neither scalars nor vectors: one FIELD block
    for (const auto& f : point_fields) {
      if (f.values.cols() == 3) out << "VECTORS " << f.name << " double\n";
      else if (f.values.cols() == 1) out << "SCALARS " << f.name << " double 1\nLOOKUP_TABLE default\n";
      else others.push_back(&f);
      if (f.values.cols() == 1 || f.values.cols() == 3)
        for (Index v = 0; v < mesh.vertex_count(); ++v) write_row(out, f.values, v);
    }
    if (!others.empty()) out << "FIELD FieldData " << others.size() << "\n";
    for (const PointField* f : others) {
      out << f->name << " " << f->values.cols() << " " << mesh.vertex_count() << " double\n";
      for (Index v = 0; v < mesh.vertex_count(); ++v) write_row(out, f->values, v);
    }
    if (!cell_fields.empty()) out << "CELL_DATA " << mesh.element_count() << "\n";
    for (const auto& f : cell_fields) {
      out << "SCALARS " << f.name << " double 1\nLOOKUP_TABLE default\n";
      for (Index t = 0; t < mesh.element_count(); ++t) out << formatted(f.values(t)) << "\n";
    }
  });
}

/// One ASCII DataArray of a .vtu: the rows of `values` (|rows| x components).
void vtu_array(std::ostream& out, const std::string& type, const std::string& name, const Eigen::MatrixXd& values) {
  out << "<DataArray type=\"" << type << "\"";
  if (!name.empty()) out << " Name=\"" << name << "\"";
  out << " NumberOfComponents=\"" << values.cols() << "\" format=\"ascii\">\n";
  for (Index r = 0; r < values.rows(); ++r) write_row(out, values, r);
  out << "</DataArray>\n";
}

void vtu(OutputFiles* files, const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields,
         const std::vector<PointField>& point_fields) {
  check_fields(path, mesh, cell_fields);
  check_point_fields(path, mesh, point_fields);
  emit(files, path, [&](std::ostream& out) {
    const int k = mesh.simplex_size();
    out << "<?xml version=\"1.0\"?>\n<!-- " << written_by(files) << " -->\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << mesh.vertex_count() << "\" NumberOfCells=\""
        << mesh.element_count() << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (Index v = 0; v < mesh.vertex_count(); ++v) {
      write_position(out, mesh, v);
      out << "\n";
    }
    out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (Index t = 0; t < mesh.element_count(); ++t) {
      for (int a = 0; a < k; ++a) out << (a ? " " : "") << mesh.elements(t, a);
      out << "\n";
    }
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (Index t = 0; t < mesh.element_count(); ++t) out << formatted(static_cast<long long>(t + 1) * k) << "\n";
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (Index t = 0; t < mesh.element_count(); ++t) out << (k == 4 ? 10 : 5) << "\n";  // VTK_TETRA, VTK_TRIANGLE
    out << "</DataArray>\n</Cells>\n";
    if (has_uv(mesh) || !point_fields.empty()) {
      out << "<PointData";
      if (has_uv(mesh)) out << " TCoords=\"uv\"";
      const auto vectors = std::find_if(point_fields.begin(), point_fields.end(), [](const PointField& f) { return f.values.cols() == 3; });
      if (vectors != point_fields.end()) out << " Vectors=\"" << vectors->name << "\"";
      out << ">\n";
      if (has_uv(mesh)) vtu_array(out, "Float64", "uv", mesh.uv);
      for (const auto& f : point_fields) vtu_array(out, "Float64", f.name, f.values);
      out << "</PointData>\n";
    }
    if (!cell_fields.empty()) {
      out << "<CellData>\n";
      for (const auto& f : cell_fields) vtu_array(out, "Float64", f.name, f.values);
      out << "</CellData>\n";
    }
    out << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  });
}

void dispatch(OutputFiles* files, const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields,
              UnstorableUv uv, const std::vector<PointField>& point_fields) {
  check_mesh_output_format(path);
  const std::string ext = lowercase_extension(path);
  if (ext == "obj") obj(files, path, mesh);
  else if (ext == "off") off(files, path, mesh, uv);
  else if (ext == "ply") ply(files, path, mesh, fields);
  else if (ext == "mesh") medit(files, path, mesh, uv);
  else if (ext == "stl") stl(files, path, mesh, uv);
  else if (ext == "vtu") vtu(files, path, mesh, fields, point_fields);
  else vtk(files, path, mesh, fields, point_fields);
}

}  // namespace

PointField displacement_field(const Mesh& rest, const Eigen::MatrixXd& positions) {
  if (positions.rows() != rest.vertex_count() || positions.cols() != rest.dimension())
    throw InvalidArgument("displacement: " + std::to_string(positions.rows()) + " x " + std::to_string(positions.cols()) +
                          " positions for a mesh of " + std::to_string(rest.vertex_count()) + " x " +
                          std::to_string(rest.dimension()));
  PointField field{"displacement", Eigen::MatrixXd::Zero(rest.vertex_count(), 3)};
  field.values.leftCols(rest.dimension()) = positions - rest.vertices;
  return field;
}

void write_obj(const std::string& path, const Mesh& mesh) { obj(nullptr, path, mesh); }
void write_off(const std::string& path, const Mesh& mesh, UnstorableUv uv) { off(nullptr, path, mesh, uv); }
void write_ply(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& face_fields) {
  ply(nullptr, path, mesh, face_fields);
}
void write_medit(const std::string& path, const Mesh& mesh, UnstorableUv uv) { medit(nullptr, path, mesh, uv); }
void write_stl(const std::string& path, const Mesh& mesh, UnstorableUv uv) { stl(nullptr, path, mesh, uv); }
void write_vtk(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields,
               const std::vector<PointField>& point_fields) {
  vtk(nullptr, path, mesh, cell_fields, point_fields);
}
void write_vtu(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields,
               const std::vector<PointField>& point_fields) {
  vtu(nullptr, path, mesh, cell_fields, point_fields);
}

void check_mesh_output_format(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext != "obj" && ext != "off" && ext != "ply" && ext != "mesh" && ext != "stl" && ext != "vtk" && ext != "vtu")
    throw InvalidArgument(path + ": " + (ext.empty() ? std::string("no extension") : "unknown output format '." + ext + "'") +
                          " (known: .obj .off .ply .mesh .stl .vtk .vtu)");
}

void write_mesh(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields, UnstorableUv uv,
                const std::vector<PointField>& point_fields) {
  dispatch(nullptr, path, mesh, fields, uv, point_fields);
}

void write_mesh(OutputFiles& files, const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields,
                UnstorableUv uv, const std::vector<PointField>& point_fields) {
  dispatch(&files, path, mesh, fields, uv, point_fields);
}

}  // namespace sqe
