#pragma once
// Binary glTF 2.0 (.glb) of a result, for browser viewers, Blender and ParaView: indexed geometry
// (each vertex once), smooth normals, the field as a custom vertex attribute and as vertex colours
// (viridis, the figures' scale), texture coordinates when the mesh has them, flipped triangles in
// a red primitive of their own.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "sqe/io/atomic_file.h"
#include "sqe/mesh.h"

namespace sqe {

struct GltfOptions {
  /// Colour scale [low, high] of the field; NaN: 0 and the 99th percentile (as the figures).
  double low = std::numeric_limits<double>::quiet_NaN();
  double high = std::numeric_limits<double>::quiet_NaN();
  /// The field's name: its vertex attribute is "_" + the name in capitals ("_ENERGY").
  std::string field_name = "energy";
};

/// The per-vertex values a per-triangle field becomes in glTF: the area-weighted mean of the
/// triangles around each vertex (0 for a vertex of no triangle).
///   mesh: triangles, |V| x 2 or 3;  values: |T|;  returns |V|
Eigen::VectorXd vertex_means(const Mesh& mesh, const Eigen::VectorXd& values);

/// Writes `mesh` with `values` per element (|T|, empty: light grey, no field attribute) and the
/// `flipped` elements in red, as .glb, atomically. A tet mesh is written as its boundary surface
/// (boundary_surface.h), each face with its tet's value and flipped when its tet is.
/// Layout: one node, one mesh with primitive 0 (the triangles not flipped, material "field") and,
/// when any are flipped, primitive 1 (material "flipped", red). Attributes (float, |V| each, shared
/// by both primitives): POSITION (z = 0 for planar meshes), NORMAL (area-weighted, unit),
/// TEXCOORD_0 when mesh.uv is present ((u, 1 - v): glTF's texture origin is the top left),
/// COLOR_0 (viridis of the vertex means; primitive 0 only) and "_NAME" (the vertex means, SCALAR).
/// Indices are UNSIGNED_INT. Throws InvalidArgument (not triangles or tets, values of the wrong
/// size, extension not .glb, too large for one buffer) or Error when writing fails.
void write_gltf(const std::string& path, const Mesh& mesh, const Eigen::VectorXd& values = {},
                const std::vector<Index>& flipped = {}, const GltfOptions& options = {});
/// The same, as one output of `files`: written to its temporary, in place at files.commit().
void write_gltf(OutputFiles& files, const std::string& path, const Mesh& mesh, const Eigen::VectorXd& values = {},
                const std::vector<Index>& flipped = {}, const GltfOptions& options = {});

}  // namespace sqe
