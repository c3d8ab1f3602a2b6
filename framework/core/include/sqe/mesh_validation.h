#pragma once
// Geometric and topological checks that every solver of sqe relies on.
#include <string>

#include "sqe/mesh.h"

namespace sqe {

struct ValidationOptions {
  /// Elements whose area (volume) is at most this times diag^2 (diag^3) count as zero-measure.
  double zero_measure_tolerance = 1e-12;
  /// Elements whose shape quality is below this are reported as near-degenerate (slivers and
  /// needles make the gradient operator ill-conditioned). Quality is 1 for an equilateral
  /// element: 4 sqrt(3) A / (sum of squared edge lengths) for triangles,
  /// 6 sqrt(2) V / (rms edge length)^3 for tets.
  double minimum_quality = 1e-6;
  /// Vertices that no element references are an error unless allowed (they make E^T W_n E
  /// singular unless constrained).
  bool allow_unreferenced_vertices = false;
};

/// Checks a mesh read from `source` (used in messages) and throws MeshError naming the first
/// problem found and the element or vertex it is at, in this order: shape of the arrays,
/// non-finite coordinates, index range, repeated indices, no elements, zero area / volume,
/// inverted tets, near-degenerate elements, unreferenced vertices, non-manifold edges / faces,
/// inconsistent orientation, non-manifold vertices (bow-ties).
void validate_mesh(const Mesh& mesh, const std::string& source = "", const ValidationOptions& options = {});

/// Shape quality of every element as defined in ValidationOptions::minimum_quality.   |T|
Eigen::VectorXd element_quality(const Mesh& mesh);

}  // namespace sqe
