#pragma once
// Binary glTF 2.0 (.glb) of a result, for browser viewers and Blender: positions, flat normals and
// one per-face field as vertex colours (viridis, the figures' scale), faces split so that every
// triangle has its own three vertices and one colour.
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
};

/// Writes `mesh` (a triangle mesh, |V| x 2 or 3 positions; for tets pass the boundary surface)
/// with `values` per triangle (|T|, empty: light grey) and `flipped` triangles in red, as .glb,
/// atomically. Layout: one node, one mesh, one triangle primitive with POSITION, NORMAL, COLOR_0
/// (float VEC3, 3|T| vertices each) in one buffer. Throws InvalidArgument (not triangles, values
/// of the wrong size, extension not .glb) or Error when writing fails.
void write_gltf(const std::string& path, const Mesh& mesh, const Eigen::VectorXd& values = {},
                const std::vector<Index>& flipped = {}, const GltfOptions& options = {});
/// The same, as one output of `files`: written to its temporary, in place at files.commit().
void write_gltf(OutputFiles& files, const std::string& path, const Mesh& mesh, const Eigen::VectorXd& values = {},
                const std::vector<Index>& flipped = {}, const GltfOptions& options = {});

}  // namespace sqe
