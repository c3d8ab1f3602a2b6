#pragma once
// Volumetric ARAP / ASAP deformation of tet meshes end to end (sec. 4.1 "Volumetric Domains",
// local/global as in sec. 5.2): hard and soft handles, W_n on tets (interior faces, B = face
// areas, A = volumes), one factorisation for all iterations, and the volume quality metrics.
#include <string>
#include <vector>

#include "sqe/apps/option_names.h"
#include "sqe/apps/registered_energy.h"
#include "sqe/apps/volume_metrics.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

struct VolumeDeformOptions {
  /// A tet energy of the registry: arap (closest rotation per tet), asap (closest similarity per
  /// tet), both local/global, or a user's.
  std::string energy = "arap";
  /// The energy's options (EnergyDescription::options); missing keys take their defaults.
  EnergyParameters energy_parameters;
  /// W_n: beta in [0, 1), its normalisation and per-facet weights (SmoothingNormOptions).
  SmoothingNormOptions norm;
  SolverOptions solver;
  LocalGlobalOptions iteration;
  /// Weight of each soft handle (penalty w |u_i - target_i|^2).
  double soft_weight = 1e3;
  /// Start: rigid-fit (the rest pose moved by the rigid motion that best fits all handles; the
  /// default) or rest; the hard handles are then set to their targets.
  SurfaceStart init = SurfaceStart::rigid_fit;
};

/// SolveSummary (result: positions |V| x 3, E_P, E_R, per-tet energy) plus the quality of the
/// deformed tets and the handles' fit.
struct VolumeDeformResult : SolveSummary {
  VolumeQuality quality;
  double max_handle_residual = 0;  // hard and soft handles
};

/// Deforms a validated tet mesh with hard and soft handles (3D positions). Throws MeshError (not
/// tetrahedral), InvalidArgument (beta outside [0, 1), bad handles, a vertex both hard and soft,
/// floating components, coincident ASAP targets) or SolverError.
VolumeDeformResult deform_volume(const Mesh& tets, const HandleSet& hard, const HandleSet& soft,
                                 const VolumeDeformOptions& options);

}  // namespace sqe
