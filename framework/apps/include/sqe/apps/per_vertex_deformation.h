#pragma once
// Laplacian editing end to end (a per-vertex energy, sec. 4.2) for planar meshes and surfaces:
// W_n = (1-beta) M_n + beta G_n^T A_mn G_n, hard and soft handles, one linear solve.
#include "sqe/beta_normalization.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"
#include "sqe/smoothing_norm.h"

#include <string>

namespace sqe {

struct LaplacianDeformOptions {
  /// W_n of sec. 4.2: beta in [0, 1) and its normalisation (SmoothingNormOptions; facet
  /// weights are for the per-element norm and must be empty here).
  SmoothingNormOptions norm;
  SolverOptions solver;
  /// Weight of each soft handle (penalty w |u_i - target_i|^2).
  double soft_weight = 1e3;
};

/// A per-vertex energy (Energy::elements are the mesh's vertices, as LaplacianEditingEnergy's)
/// minimised in the piecewise-linear W_n with hard and soft handles (|handles| x d positions) by
/// one linear solve. result.element_energy is per triangle, as deform_laplacian's. Throws as
/// deform_laplacian, SolverError "stage: why".
SolveSummary deform_per_vertex(const Energy& energy, const HandleSet& hard, const HandleSet& soft,
                               const LaplacianDeformOptions& options, const std::string& stage);

/// Laplacian editing (LaplacianEditingEnergy) of a planar (2 coordinates) or surface (3) mesh
/// with hard and soft handles (|handles| x d positions). result.element_energy is per triangle:
/// each vertex's share of E_P split over its triangles in proportion to their areas (sums to
/// E_P), so it can be written and drawn as a face field like the per-triangle energies'.
/// Throws InvalidArgument (bad handles, floating components), MeshError (see the energy) or
/// SolverError "laplacian: why".
SolveSummary deform_laplacian(const Mesh& mesh, const HandleSet& hard, const HandleSet& soft,
                              const LaplacianDeformOptions& options);

/// Per-vertex values (|V|) split over the triangles at each vertex in proportion to area. |T|
Eigen::VectorXd vertex_shares_to_elements(const Mesh& mesh, const Eigen::VectorXd& vertex_values);

}  // namespace sqe
