#pragma once
// Planar deformation end to end: energy (asap, larap, arap, poisson, laplacian), W_n, handles,
// factorisation, the ARAP iteration, and the quality metrics every report carries.
#include <memory>
#include <string>
#include <vector>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/option_names.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"

namespace sqe {

struct PlanarDeformOptions {
  /// asap, larap (linear, sec. 5.1), arap (local/global, sec. 5.2), poisson (fit the rest pose's
  /// gradients, eq. 15-16), laplacian (per vertex, sec. 4.2: deform_laplacian; Tikhonov refused).
  PlanarEnergy energy = PlanarEnergy::asap;
  double beta = 0.0;
  bool scale_invariant = false;
  /// energy-smoothness (W_n, the default), none (beta ignored: A_n) or a Tikhonov baseline:
  /// (1-beta) E_P + beta E_R^T (see tikhonov.h).
  Regularizer regularizer = Regularizer::energy_smoothness;
  SolverOptions solver;
  /// arap: start from asap (default, as the paper authors' demo), larap or rest, each solved
  /// with the same beta and handles.
  ArapStart init = ArapStart::asap;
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

/// The linear planar energies by name: asap, larap, poisson (fitting the rest pose's gradients).
/// Throws InvalidArgument for another energy.
std::unique_ptr<Energy> make_linear_planar_energy(PlanarEnergy energy, const Mesh& mesh);

/// Names of PlanarDeformOptions::energy (names<PlanarEnergy>()).
std::vector<std::string> planar_deformation_energies();

/// Throws InvalidArgument for beta outside [0, 1): the checks that need no mesh (names are
/// checked where they are parsed, by parse_name).
void check_planar_names(const PlanarDeformOptions& options);

/// Deforms a planar mesh (validated, 2 coordinates) with hard handles. Throws InvalidArgument
/// (beta, floating components, bad handles) or SolverError when a
/// factorisation or solve fails (the message says which stage and why).
PlanarDeformResult deform_planar(const Mesh& planar_mesh, const HandleSet& handles, const PlanarDeformOptions& options);

}  // namespace sqe
