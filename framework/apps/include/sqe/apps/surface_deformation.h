#pragma once
// Surface deformation end to end: ARAP (sec. 5.3; per-triangle or spokes-and-rims rotations) or
// Laplacian editing; hard handles (any vertex, also interior) and soft handles (weighted), W_n,
// local/global iteration from the rest pose or a rigid fit.
#include <string>
#include <vector>

#include "sqe/apps/option_names.h"
#include "sqe/apps/registered_energy.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

struct SurfaceDeformOptions {
  /// A surface energy of the registry: arap (per-triangle rotations, sec. 5.3), arap-spokes
  /// (per-vertex rotations, SpokesAndRimsArapEnergy; both local/global with SmoothingNorm),
  /// laplacian (one linear solve with PiecewiseLinearSmoothingNorm: deform_per_vertex; init and
  /// iteration unused), or a user's.
  std::string energy = "arap";
  /// The energy's options (EnergyDescription::options); missing keys take their defaults.
  EnergyParameters energy_parameters;
  /// W_n: beta in [0, 1), its normalisation and per-facet weights (SmoothingNormOptions).
  SmoothingNormOptions norm;
  SolverOptions solver;
  LocalGlobalOptions iteration;
  /// Weight of each soft handle (penalty w |u_i - target_i|^2).
  double soft_weight = 1e3;
  /// Start: rigid-fit (the rest pose moved by the rigid motion that best fits all handles,
  /// Kabsch; the default) or rest; the hard handles are then set to their targets.
  SurfaceStart init = SurfaceStart::rigid_fit;
};

/// SolveSummary (result: positions |V| x 3, E_P, E_R, per-element energy) plus the handles' fit.
struct SurfaceDeformResult : SolveSummary {
  double max_handle_residual = 0;  // hard and soft handles
};

/// Deforms a validated surface (3 coordinates) with hard and soft handles (3D positions). Throws InvalidArgument (bad handles, a
/// vertex both hard and soft, floating components) or SolverError.
SurfaceDeformResult deform_surface(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                                   const SurfaceDeformOptions& options);

/// The rigid motion (R, t) minimising sum |R p_i + t - q_i|^2 (Kabsch, det R = +1).
/// points, targets: k x 3.
std::pair<Eigen::Matrix3d, Eigen::Vector3d> best_rigid_fit(const Eigen::MatrixXd& points, const Eigen::MatrixXd& targets);

/// The start of a local/global deformation in 3D: `mesh`'s rest positions (|V| x 3), moved by
/// best_rigid_fit of all hard and soft handles for SurfaceStart::rigid_fit (unmoved without
/// handles), then the hard handles set to their targets. Surfaces and tet meshes alike.
Eigen::MatrixXd deformation_start(const Mesh& mesh, const HandleSet& hard, const HandleSet& soft, SurfaceStart init);

}  // namespace sqe
