#pragma once
// Geometric and topological checks that every solver of sqe relies on.
#include <string>
#include <vector>

#include "sqe/mesh.h"
#include "sqe/topology.h"

namespace sqe {

/// Tets whose quality (element_quality: the volume-length ratio) is below this are slivers for
/// `sqe check`, which refuses them unless --allow-slivers. A flat sliver (four vertices near a
/// square) has quality about its smallest dihedral angle in degrees / 62: 0.05 is about 3 degrees.
/// The Kuhn tets of tet_box on cubes have quality 0.657, a regular tet 1.
inline constexpr double kSliverQuality = 0.05;

struct ValidationOptions {
  /// Elements whose area (volume) is at most this times diag^2 (diag^3) count as zero-measure.
  double zero_measure_tolerance = 1e-12;
  /// Elements whose shape quality is below this are reported as near-degenerate (slivers and
  /// needles make the gradient operator ill-conditioned). Quality is 1 for an equilateral
  /// element: 4 sqrt(3) A / (sum of squared edge lengths) for triangles,
  /// 6 sqrt(2) V / (rms edge length)^3 for tets.
  double minimum_quality = 1e-6;
  /// Tetrahedra whose quality is below this are refused as slivers (MeshError listing them with
  /// their qualities, see QualitySummary::describe_below); 0, the default, accepts them (only
  /// minimum_quality applies). Checked after the inverted and zero-volume tets, which are always
  /// refused. Triangle meshes ignore it.
  double sliver_quality = 0.0;
  /// Vertices that no element references are an error unless allowed (they make E^T W_n E
  /// singular unless constrained).
  bool allow_unreferenced_vertices = false;
};

/// Checks a mesh read from `source` (used in messages) and throws MeshError naming the first
/// problem found and the element or vertex it is at, in this order: shape of the arrays,
/// non-finite coordinates, index range, repeated indices, no elements, zero area / volume,
/// inverted tets, near-degenerate elements, slivers (when sliver_quality > 0), unreferenced
/// vertices, non-manifold edges / faces, inconsistent orientation, non-manifold vertices (bow-ties).
void validate_mesh(const Mesh& mesh, const std::string& source = "", const ValidationOptions& options = {});
/// validate_mesh, returning the interior facets (interior_facets(mesh)) it built for its edge and
/// face checks: the topology checks after it (boundary loops, a disk's check) reuse them instead
/// of sorting every facet again.
InteriorFacets validated_interior_facets(const Mesh& mesh, const std::string& source = "",
                                         const ValidationOptions& options = {});

/// Shape quality of every element as defined in ValidationOptions::minimum_quality, in [0, 1]
/// (for tets the volume-length ratio 6 sqrt(2) V / l_rms^3, which goes to 0 for every kind of
/// degenerate tet: slivers, needles, caps, wedges). Unsigned: an inverted tet has the quality of
/// its mirror image.   |T|
Eigen::VectorXd element_quality(const Mesh& mesh);

/// The qualities of a mesh for reports: minimum, mean, the worst element, and the elements below
/// a threshold (slivers, for tets and kSliverQuality).
struct QualitySummary {
  double minimum = 0.0;
  double mean = 0.0;
  Index worst = -1;  ///< an element of minimum quality (the first)
  double threshold = 0.0;
  std::vector<Index> below;          ///< elements whose quality < threshold, increasing
  std::vector<double> below_quality;  ///< their qualities
  bool tetrahedral = false;
  /// "2 tetrahedra are slivers (quality below 0.05): 17 (0.0123), 40 (0.031)" (the first ten
  /// listed, then "..."); "" when none is below.
  std::string describe_below() const;
};

/// element_quality(mesh) summarised, with the elements below `threshold`. Needs elements.
QualitySummary summarize_quality(const Mesh& mesh, double threshold = kSliverQuality);

/// Vertices at exactly the position of another vertex (each group of k counts k): an unwelded
/// seam splits a mesh into pieces that deform apart, a soup shares nothing. Zero for a welded mesh.
Index coincident_vertex_count(const Mesh& mesh);

}  // namespace sqe
