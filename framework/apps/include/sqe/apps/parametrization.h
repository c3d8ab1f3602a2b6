#pragma once
// Surface parametrisation end to end (sec. 5.5): disk-topology checks, pins, LSCM, ARAP
// parametrisation started from LSCM, and the UV quality metrics.
#include <string>
#include <vector>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/option_names.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

/// Throws MeshError unless the surface is a topological disk (one component, one boundary loop,
/// Euler characteristic 1); the message says what it is instead: closed (with its genus),
/// several boundary loops, several components, or a disk with handles (genus > 0).
void check_disk_topology(const Mesh& surface, const std::string& source = "");
/// The same check on the surface's interior facets, built already (interior_facets(surface), e.g.
/// by validated_interior_facets): no sort of all edges.
void check_disk_topology(const Mesh& surface, const InteriorFacets& facets, const std::string& source = "");

/// Two boundary vertices far apart (the ends of a double sweep of farthest boundary vertices),
/// placed at (0, 0) and (d, 0) with d their distance in 3D.
HandleSet default_pins(const Mesh& surface);

/// Harmonic map of a disk onto a circle of the surface's area: boundary by arc length, interior
/// minimising the Dirichlet energy (cotan weights) in the W_n norm of `norm`.   |V| x 2
Eigen::MatrixXd harmonic_disk_map(const Mesh& surface, const SmoothingNorm& norm, const SolverOptions& solver);

struct ParametrizeOptions {
  ParametrizeMethod method = ParametrizeMethod::lscm;  // lscm, arap started from `init`, or slim
  /// arap: start from lscm (default, as Liu et al.; same pins and beta) or harmonic (boundary on
  /// a circle of the surface's area, interior harmonic with cotan weights: no crushed interior).
  ParametrizeStart init = ParametrizeStart::lscm;
  /// W_n: beta in [0, 1), its normalisation and per-facet weights (SmoothingNormOptions).
  SmoothingNormOptions norm;
  /// slim: edge weights of the Tutte start (boundary on a circle of the surface's area).
  TutteWeights tutte = TutteWeights::uniform;
  SolverOptions solver;
  LocalGlobalOptions iteration;  // arap and slim (slim: on_iteration gets the symmetric Dirichlet energy)
};

/// Distortion of a UV map from the singular values of each triangle's 2D deformation gradient
/// (in its own frame): conformal sigma1/sigma2, area sigma1*sigma2, isometric max(sigma1, 1/sigma2).
struct UvDistortion {
  Summary conformal, area, isometric;
  Eigen::VectorXd conformal_per_element;
};
UvDistortion uv_distortion(const Mesh& surface, const Eigen::MatrixXd& uv);

/// Triangles whose UV image has non-positive signed area.
std::vector<Index> uv_flipped_triangles(const Mesh& surface, const Eigen::MatrixXd& uv);

/// SolveSummary (result: UVs as positions, E_P, E_R, per-element energy) plus the UV metrics.
struct ParametrizeResult : SolveSummary {
  Eigen::MatrixXd uv;  // |V| x 2
  std::vector<Index> flipped;
  UvDistortion distortion;
  HandleSet pins;  // the pins of the last stage (ARAP with default pins: the first only)
  std::string stop_reason;  // slim: "tolerance", "iterations" or "no descent" (SlimResult); else empty
};

/// Parametrises a validated disk-topology surface (3 coordinates). `pins`: null for the default
/// pair (ARAP then keeps only the first, at its LSCM position: ARAP fixes the scale itself);
/// otherwise any number, boundary or interior (at least two for LSCM), used by lscm and arap.
/// slim (sqe/apps/slim_parametrization.h) pins one vertex: the first default pin where the
/// Tutte start puts it, or the one user pin (the start translated onto it); its result.energy is
/// the symmetric Dirichlet energy, energy_history per iteration, and it never flips a triangle.
/// Throws MeshError (not a disk), InvalidArgument (bad pins, beta; slim: more than one pin) or
/// SolverError.
ParametrizeResult parametrize(const Mesh& surface, const HandleSet* pins, const ParametrizeOptions& options);

}  // namespace sqe
