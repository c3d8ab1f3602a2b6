#pragma once
// Reading and writing meshes. Readers check what a parser can see (truncation, malformed numbers,
// NaN/Inf coordinates, out-of-range and repeated indices, polygons) and name the file and line;
// geometric and topological checks are in mesh_validation.h. Writers are atomic: the file appears
// complete or not at all.
#include <string>
#include <vector>

#include "sqe/mesh.h"

namespace sqe {

/// Largest vertex or element count a reader accepts (the range of sqe::Index). Every count in a
/// file is also checked against what the rest of the file can hold before anything is allocated.
inline constexpr long long kMaxMeshCount = 2147483647;

struct ReadOptions {
  /// Fan-triangulate convex polygons instead of refusing them; each one is reported in
  /// ReadResult::notes. Non-convex polygons are always refused.
  bool triangulate_polygons = false;
};

struct ReadResult {
  Mesh mesh;
  /// What the reader changed or ignored (triangulated polygons, dropped boundary triangles of a
  /// tet mesh, ...), one line each.
  std::vector<std::string> notes;
};

/// Reads a mesh, format by extension: .obj (v, vt, vn, f with v, v/vt, v//vn, v/vt/vn forms and
/// negative indices), .off (also COFF/NOFF headers), .ply (ascii, binary_little_endian,
/// binary_big_endian), .mesh (Medit: Triangles or Tetrahedra, 1-based), .node/.ele (TetGen; either
/// name of the pair; index base 0 or 1, taken from the first node). Indices and counts must be
/// integers written as integers ("2.0", "1e3", "nan" are refused) within kMaxMeshCount; PLY
/// vertex properties u/v (or s/t, texture_u/texture_v) become mesh.uv.
/// Throws ParseError whose message starts with the file and the line ("FILE:LINE: ") or, in binary
/// PLY, the byte offset ("FILE: byte N: ").
ReadResult read_mesh(const std::string& path, const ReadOptions& options = {});

/// Named per-element scalar field, for PLY and VTK output.      values: |T|
struct ElementField {
  std::string name;
  Eigen::VectorXd values;
};

/// OBJ with `v` (deformed or rest positions, z = 0 for planar), optional `vt` from mesh.uv and
/// faces `f a/a b/b c/c` when uv is present. Triangle meshes only.
void write_obj(const std::string& path, const Mesh& mesh);
/// OFF, triangle meshes only.
void write_off(const std::string& path, const Mesh& mesh);
/// ASCII PLY with optional per-face scalars (`property double NAME` in the face element).
void write_ply(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& face_fields = {});
/// Medit .mesh (1-based) with Triangles or Tetrahedra.
void write_medit(const std::string& path, const Mesh& mesh);
/// Legacy ASCII VTK unstructured grid with per-cell scalar fields (opens in ParaView).
void write_vtk(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields = {});
/// Picks the writer by extension (.obj .off .ply .mesh .vtk); throws InvalidArgument otherwise.
void write_mesh(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields = {});

}  // namespace sqe
