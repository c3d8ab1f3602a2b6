#pragma once
// An injective (flip-free) nonlinear reference for planar deformation and disk parametrisation, the role bounded-distortion
// maps play in the paper's Fig. 6: the symmetric Dirichlet energy
//   E_SD(u) = sum_t A_t (||F_t||^2 + ||F_t^{-1}||^2) / sum_t A_t      (4 for a rigid motion)
// is minimised by L-BFGS (Ceres' GradientProblemSolver) with every evaluation at an inverted or
// degenerate triangle refused, so the line search backtracks instead of stepping across the
// barrier det F_t = 0. The hard handles cannot be put on their targets at once without inverting
// triangles, so they are moved there in stages from the rest pose: a stage moves them by a
// fraction of the way that keeps every triangle positive (halved until it does), then the free
// vertices relax. Every accepted iterate is flip-free, the rest pose included; the result has the
// handles exactly on their targets.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sqe/handles.h"
#include "sqe/mesh.h"

namespace sqe {

struct InjectiveOptions {
  /// Largest fraction of the handles' way moved in one stage, in (0, 1].
  double max_stage_step = 0.125;
  /// Smallest stage step before giving up (the handles cannot move without inverting), in (0, 1).
  double min_stage_step = 1e-6;
  /// L-BFGS iterations per stage (the last stage: until the tolerances), >= 1.
  int iterations_per_stage = 200;
  int final_iterations = 5000;
  /// Ceres' relative function tolerance and gradient tolerance of each L-BFGS run.
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-10;
  /// Empty when valid, otherwise the first wrong option and why.
  std::string validate() const;
};

struct InjectiveResult {
  Eigen::MatrixXd positions;  // |V| x 2, hard handles on their targets
  double energy = 0;          // E_SD (area-normalised; 4 = rigid)
  int stages = 0;             // handle moves (the last one reaches the targets)
  int iterations = 0;         // L-BFGS iterations over all stages
  bool converged = false;     // the last L-BFGS run met a tolerance
  double min_area_ratio = 0;  // min over triangles of deformed / rest signed area (> 0: no flip)
  double seconds = 0;
  std::string message;        // Ceres' termination message of the last run
};

/// The symmetric Dirichlet energy E_SD of `positions` (|V| x 2) on a rest triangle mesh: a planar
/// one (F_t in the plane's coordinates) or a surface (a UV map: F_t in each triangle's frame);
/// +inf when some triangle is inverted or degenerate.
double symmetric_dirichlet_energy(const Mesh& rest, const Eigen::MatrixXd& positions);

/// Minimises E_SD with the hard handles on their targets, never leaving the flip-free set.
/// Throws InvalidArgument (bad handles or options, a rest triangle that is not positive) or
/// SolverError when the handles cannot reach their targets without inverting a triangle.
InjectiveResult injective_planar_deformation(const Mesh& planar_rest, const HandleSet& handles,
                                             const InjectiveOptions& options = {});

/// Tutte's embedding of a disk: boundary loop on the unit circle by arc length, every interior
/// vertex the mean of its neighbours. Flip-free for any disk triangulation (up to one global
/// mirror: the circle follows the loop's orientation).   |V| x 2
/// Throws MeshError when the mesh has not exactly one boundary loop.
Eigen::MatrixXd tutte_disk_map(const Mesh& disk);

/// The injective parametrisation reference: E_SD of a disk surface's UV map (each triangle's
/// F_t in its own frame), minimised by L-BFGS behind the same barrier from Tutte's map, with no
/// pins (E_SD is invariant under rigid motions of the UVs). positions: the UVs, |V| x 2;
/// min_area_ratio: min det F_t (> 0: no flip). Throws InvalidArgument (not a surface), MeshError
/// (not a disk) or SolverError (a start that inverts: an inconsistently oriented surface).
InjectiveResult injective_parametrization(const Mesh& disk, const InjectiveOptions& options = {});

}  // namespace sqe
