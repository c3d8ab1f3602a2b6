#pragma once
// Reading and writing meshes. Readers check what a parser can see (truncation, malformed numbers,
// NaN/Inf coordinates, out-of-range and repeated indices, polygons) and name the file and line;
// geometric and topological checks are in mesh_validation.h. Writers are atomic: the file appears
// complete or not at all.
#include <string>
#include <vector>

#include "sqe/io/atomic_file.h"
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

/// Named per-element scalar field, for PLY and VTK output and what the VTK readers return.
/// values: |T|
struct ElementField {
  std::string name;
  Eigen::VectorXd values;
};

/// Named per-vertex field, for VTK output (legacy and XML) and what the VTK readers return.
/// values: |V| x c, c >= 1 (3 components: a vector ParaView can warp by or draw as glyphs).
struct PointField {
  std::string name;
  Eigen::MatrixXd values;
};

/// The point field "displacement": positions - rest.vertices, z = 0 added for planar meshes so
/// that ParaView's Warp By Vector and Glyph filters take it.          positions: |V| x dim
PointField displacement_field(const Mesh& rest, const Eigen::MatrixXd& positions);

struct ReadResult {
  Mesh mesh;
  /// Fields of a .vtk or .vtu file, in file order: one value per element of `mesh` (scalars
  /// only; a value of a cell that is not an element of the mesh is dropped, of a polygon split by
  /// triangulate_polygons repeated), and per vertex (any component count; the texture coordinates
  /// go to mesh.uv instead). Empty for other formats.
  std::vector<ElementField> element_fields;
  std::vector<PointField> point_fields;
  /// What the reader changed or ignored (triangulated polygons, dropped boundary triangles of a
  /// tet mesh, ...), one line each.
  std::vector<std::string> notes;
  /// The triangle elements a tet mesh's file holds besides its tets (Medit `Triangles`, Gmsh
  /// type 2), 0-based, not part of `mesh` and not range-checked; usually its boundary, which
  /// `sqe check` compares them with. Empty for other files.   |file triangles| x 3
  Eigen::Matrix<Index, Eigen::Dynamic, 3, Eigen::RowMajor> file_triangles;
};

/// Reads a mesh, format by extension: .obj (v, vt, vn, f with v, v/vt, v//vn, v/vt/vn forms and
/// negative indices), .off (also COFF/NOFF headers), .ply (ascii, binary_little_endian,
/// binary_big_endian), .mesh (Medit: Triangles or Tetrahedra, 1-based), .node/.ele (TetGen; either
/// name of the pair; index base 0 or 1, taken from the first node), .msh (Gmsh, ASCII format 2.2
/// or 4.1, binary 4.1: linear tetrahedra (type 4) make the mesh, or without them linear
/// triangles (type 2); every other element is ignored with a note; node tags, which need not be
/// contiguous, are mapped to 0-based indices in file order; $PhysicalNames, $Entities and other
/// sections are skipped). Tets keep the file's vertex order (Medit, TetGen and Gmsh all use the
/// positive orientation); validate_mesh refuses inverted ones. Gmsh and OBJ/OFF/PLY vertices are
/// 3D even when every z is 0 (to_planar drops it); Medit "Dimension 2" and 2D TetGen give 2D.
/// Indices and counts must be integers written as integers ("2.0", "1e3", "nan" are refused)
/// within kMaxMeshCount; PLY vertex properties u/v (or s/t, texture_u/texture_v) become mesh.uv.
/// .stl: ASCII or binary, corners with equal coordinates welded into one vertex (a note says how
/// many). .vtk (legacy, ASCII or BINARY, UNSTRUCTURED_GRID or POLYDATA, 2.0 to 5.1) and .vtu (XML,
/// ascii / base64 / raw appended, uncompressed): the tetrahedra, or without them the triangles and
/// polygons (other cells ignored with a note); texture coordinates become mesh.uv, other arrays
/// ReadResult::point_fields and element_fields.
/// Throws ParseError whose message starts with the file and the line ("FILE:LINE: ") or, in binary
/// PLY, STL, legacy VTK and Gmsh, the byte offset ("FILE: byte N: "); running out of memory is a ParseError naming the file too.
ReadResult read_mesh(const std::string& path, const ReadOptions& options = {});

/// The files read_mesh(path) opens: `path`, or for TetGen (.node or .ele) both files of the pair,
/// .node first. Outputs must not replace any of them, and a run id hashes all of them.
std::vector<std::string> mesh_files_read(const std::string& path);

/// What a writer does with mesh.uv when its format cannot store texture coordinates (OFF, Medit).
enum class UnstorableUv {
  refuse,  ///< throw InvalidArgument naming the formats that can (OBJ, PLY, VTK)
  drop,    ///< write the geometry only (e.g. a deformed copy of a textured input)
};

/// OBJ, OFF and PLY store triangles: a tet mesh is written as its boundary surface
/// (boundary_surface.h: outward triangles on the boundary vertices only, renumbered in increasing
/// order), and a per-tet field as the value of each face's tet.

/// OBJ with `v` (deformed or rest positions, z = 0 for planar), optional `vt` from mesh.uv and
/// faces `f a/a b/b c/c` when uv is present. Triangle meshes, or the boundary of a tet mesh.
/// Throws InvalidArgument.
void write_obj(const std::string& path, const Mesh& mesh);
/// OFF: triangle meshes, or the boundary of a tet mesh. OFF has no texture coordinates: a mesh
/// with uv is refused (InvalidArgument) unless `uv` is UnstorableUv::drop.
void write_off(const std::string& path, const Mesh& mesh, UnstorableUv uv = UnstorableUv::refuse);
/// ASCII PLY: vertex x y z, plus u v when mesh.uv is present (the names VTK's and meshio's PLY
/// readers take as texture coordinates); faces as `vertex_indices` with one `property double NAME`
/// per field. VTK's vtkPLYReader (ParaView) reads no other face properties than intensity and
/// colours, so open fields in ParaView from the VTK output. Triangle meshes, or the boundary of a
/// tet mesh with `face_fields` given per tet. Throws InvalidArgument (field of the wrong size).
void write_ply(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& face_fields = {});
/// Medit .mesh (1-based) with Triangles or Tetrahedra. Medit has no texture coordinates: a mesh
/// with uv is refused (InvalidArgument) unless `uv` is UnstorableUv::drop.
void write_medit(const std::string& path, const Mesh& mesh, UnstorableUv uv = UnstorableUv::refuse);
/// STL (ASCII, every coordinate with 17 significant digits so that it reads back to the same
/// double): one facet per triangle with its unit normal. Triangle meshes, or the boundary of a tet
/// mesh. STL has neither texture coordinates nor fields: a mesh with uv is refused
/// (InvalidArgument) unless `uv` is UnstorableUv::drop. Fields are not written.
void write_stl(const std::string& path, const Mesh& mesh, UnstorableUv uv = UnstorableUv::refuse);
/// Legacy ASCII VTK unstructured grid (VTK_TRIANGLE 5 or VTK_TETRA 10 cells) with per-cell scalar
/// fields (CELL_DATA SCALARS) and POINT_DATA: mesh.uv as TEXTURE_COORDINATES `uv` (ParaView's
/// texture coordinates; meshio 5's legacy reader refuses that section, read .vtu there), then each
/// point field as VECTORS (3 components), SCALARS (1) or a FIELD array (any other count).
/// Throws InvalidArgument (field of the wrong size).
void write_vtk(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields = {},
               const std::vector<PointField>& point_fields = {});
/// VTK XML unstructured grid (.vtu, ASCII, Float64 with 17 digits): the same content as
/// write_vtk, mesh.uv as the PointData array `uv` marked TCoords, the first 3-component point
/// field marked Vectors. Opens in ParaView (also in .pvd series) and meshio.
/// Throws InvalidArgument (field of the wrong size).
void write_vtu(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields = {},
               const std::vector<PointField>& point_fields = {});
/// Picks the writer by extension (.obj .off .ply .mesh .stl .vtk .vtu); throws InvalidArgument
/// otherwise. `fields` go to PLY and VTK, `point_fields` to VTK only. `uv` applies to OFF, Medit
/// and STL; the default drops texture coordinates there, for outputs where they are incidental
/// (pass refuse where they are the result).
void write_mesh(const std::string& path, const Mesh& mesh, const std::vector<ElementField>& fields = {},
                UnstorableUv uv = UnstorableUv::drop, const std::vector<PointField>& point_fields = {});
/// The same, as one output of `files`: written to its temporary, in place at files.commit().
void write_mesh(OutputFiles& files, const std::string& path, const Mesh& mesh,
                const std::vector<ElementField>& fields = {}, UnstorableUv uv = UnstorableUv::drop,
                const std::vector<PointField>& point_fields = {});
/// Throws InvalidArgument unless `path` has an extension write_mesh writes (.obj .off .ply .mesh
/// .stl .vtk .vtu): for checking an output before the work that produces it.
void check_mesh_output_format(const std::string& path);

}  // namespace sqe
