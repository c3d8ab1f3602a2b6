#pragma once
// Internal to sqe::io: what a reader collects before the checks every format shares
// (finish_mesh in mesh_io_read.cpp), and the helpers the readers in separate files use.
#include <array>
#include <fstream>
#include <string>
#include <vector>

#include "sqe/io/mesh_io.h"
#include "sqe/io/text_tokenizer.h"

namespace sqe::io_detail {

/// Raw content of a file before the shared checks.
struct RawMesh {
  std::vector<std::array<double, 3>> positions;
  std::vector<long> position_lines;  // where each came from: a line, or a byte offset (below)
  int dimension = 3;
  bool tetrahedral = false;
  std::vector<std::vector<long>> elements;  // 0-based indices, any count
  std::vector<long> element_lines;
  std::vector<std::array<double, 2>> uv;  // per vertex, when known
  std::vector<std::string> notes;
  /// A tet mesh's own triangle elements (Medit Triangles, Gmsh type 2), 0-based: not part of the
  /// mesh, kept for comparing with its boundary (ReadResult::file_triangles).
  std::vector<std::vector<long>> side_triangles;
  bool locations_are_bytes = false;  // binary PLY: *_lines hold byte offsets
  std::vector<ElementField> element_fields;  // one value per entry of `elements`
  std::vector<PointField> point_fields;      // one row per position
};

/// Opens `path` for reading; ParseError "PATH: cannot open: REASON" (or "is a folder") otherwise.
std::ifstream open_or_throw(const std::string& path, std::ios::openmode mode = std::ios::in);

/// Appends the position in tokens[first, first + count) (z = 0 when count is 2) with the current
/// line; ParseError for too few, malformed or non-finite coordinates, naming the vertex.
void read_position(const TextTokenizer& text, const std::vector<std::string>& tokens, size_t first, int count,
                   RawMesh& raw);

/// Gmsh .msh: ASCII 2.2 or 4.1 (gmsh_reader.cpp), binary 4.1 (gmsh_binary_reader.cpp).
RawMesh read_gmsh(const std::string& path);
RawMesh read_gmsh_binary(const std::string& path);
/// "triangle" / "triangles", "element of type 99", ...: gmsh element types in notes.
std::string gmsh_element_type_name(long long type, long long count);
/// Legacy VTK .vtk, ASCII or binary (vtk_reader.cpp).
RawMesh read_legacy_vtk(const std::string& path);
/// VTK XML .vtu (vtu_reader.cpp).
RawMesh read_vtu(const std::string& path);
/// STL, ASCII or binary, corners welded by exact equality (stl_reader.cpp).
RawMesh read_stl(const std::string& path);

}  // namespace sqe::io_detail
