#pragma once
// Planar deformation end to end: a registered planar energy (asap, larap, arap, poisson,
// laplacian or a user's: sqe/energy_registry.h), W_n, handles, factorisation, the local/global
// iteration, and the quality metrics every report carries.
#include <memory>
#include <string>
#include <vector>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/option_names.h"
#include "sqe/apps/registered_energy.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

struct PlanarDeformOptions {
  /// A planar energy of the registry: asap, larap (linear, sec. 5.1), arap (local/global, sec.
  /// 5.2), poisson (fit the rest pose's gradients, eq. 15-16), laplacian (per vertex, sec. 4.2:
  /// deform_per_vertex; Tikhonov refused), or a user's.
  std::string energy = "asap";
  /// The energy's options (EnergyDescription::options), key to value; missing keys take their defaults.
  EnergyParameters energy_parameters;
  /// W_n: beta in [0, 1), its normalisation and per-facet weights (SmoothingNormOptions).
  SmoothingNormOptions norm;
  /// energy-smoothness (W_n, the default), none (beta ignored: A_n) or a Tikhonov baseline:
  /// (1-beta) E_P + beta E_R^T (see tikhonov.h).
  Regularizer regularizer = Regularizer::energy_smoothness;
  SolverOptions solver;
  /// Local/global energies (arap): start from asap (default, as the paper authors' demo), larap
  /// or rest, each solved with the same beta and handles.
  ArapStart init = ArapStart::asap;
  /// Local/global energies: number of steps or tolerance (see LocalGlobalOptions).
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

/// A linear per-element planar energy of the registry on `mesh` (asap, larap, poisson: targets
/// the rest pose's gradients, or a user's). Throws InvalidArgument for an unknown name, bad
/// options, or a local/global (arap) or per-vertex (laplacian) energy.
std::unique_ptr<Energy> make_linear_planar_energy(const std::string& energy, const Mesh& mesh,
                                                  const EnergyParameters& parameters = {});

/// Names of PlanarDeformOptions::energy: the registry's planar energies.
std::vector<std::string> planar_deformation_energies();

/// Throws InvalidArgument for beta outside [0, 1), an energy that is not a registered planar
/// one or options it does not take: the checks that need no mesh.
void check_planar_names(const PlanarDeformOptions& options);

/// Deforms a planar mesh (validated, 2 coordinates) with hard handles. Throws InvalidArgument
/// (beta, floating components, bad handles) or SolverError when a
/// factorisation or solve fails (the message says which stage and why).
PlanarDeformResult deform_planar(const Mesh& planar_mesh, const HandleSet& handles, const PlanarDeformOptions& options);

}  // namespace sqe
