#pragma once
// Planar deformation end to end: energy by name (asap, larap, arap, poisson), W_n, handles,
// factorisation, the ARAP iteration, and the quality metrics every report carries.
#include <string>
#include <vector>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"

namespace sqe {

struct PlanarDeformOptions {
  /// "asap", "larap" (linear, sec. 5.1), "arap" (local/global, sec. 5.2), "poisson" (fit the
  /// rest pose's gradients, eq. 15-16).
  std::string energy = "asap";
  double beta = 0.0;
  bool scale_invariant = false;
  /// "energy-smoothness" (W_n, the default), "none" (beta ignored: A_n) or a Tikhonov baseline
  /// "tikhonov-u1|u2|d1|d2|identity": (1-beta) E_P + beta E_R^T (see tikhonov.h).
  std::string regularizer = "energy-smoothness";
  SolverOptions solver;
  /// arap: start from "asap" (default, as the paper authors' demo), "larap" or "rest", each
  /// solved with the same beta and handles.
  std::string init = "asap";
  /// arap: number of steps or tolerance (see LocalGlobalOptions).
  LocalGlobalOptions iteration;
};

/// SolveSummary (result: positions, E_P, E_R, per-element energy, E_R^T as extra_energy; for the
/// linear energies energy_history has one entry) plus the planar metrics.
struct PlanarDeformResult : SolveSummary {
  std::vector<Index> flipped;  // triangles with non-positive signed area
  PlanarDistortion distortion;
  double max_handle_residual = 0;
  double smoothing_norm_seconds = 0;
};

/// Names accepted by PlanarDeformOptions::energy.
std::vector<std::string> planar_deformation_energies();

/// Throws InvalidArgument for beta outside [0, 1) or an unknown energy or regulariser name (the
/// message lists the known ones): the checks that need no mesh.
void check_planar_names(const PlanarDeformOptions& options);

/// Deforms a planar mesh (validated, 2 coordinates) with hard handles. Throws InvalidArgument
/// (unknown energy or init, beta, floating components, bad handles) or SolverError when a
/// factorisation or solve fails (the message says which stage and why).
PlanarDeformResult deform_planar(const Mesh& planar_mesh, const HandleSet& handles, const PlanarDeformOptions& options);

}  // namespace sqe
