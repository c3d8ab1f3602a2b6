#pragma once
// A parametrisation that never folds: SLIM (Rabinovich et al. 2017) on the symmetric Dirichlet
// energy, from a Tutte embedding, with Smith and Schaefer's (2015) flip-free step bound.
//
//   Tutte start (boundary on a circle, positive weights: no flips)
//   repeat: reweight the proxy at U (per-triangle SVD: W_t, R_t), refactorise (pattern kept),
//           solve the proxy with one vertex pinned -> U_p, D = U_p - U,
//           a = min(1, 0.8 * largest flip-free step along D), halve a until Armijo holds on E_SD,
//           U += a D
//   until the relative change of E_SD is below the tolerance.
#include <functional>
#include <string>
#include <vector>

#include "sqe/energies/tutte.h"
#include "sqe/linear_solver.h"
#include "sqe/local_global.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

/// The boundary loop of a disk on a circle of the surface's area (radius sqrt(A / pi)), by arc
/// length from the loop's first vertex. Throws MeshError without exactly one boundary loop.
HandleSet boundary_on_circle(const Mesh& surface);

/// Tutte embedding of a disk (|V| x 2): boundary_on_circle, interior minimising TutteEnergy with
/// `weights` (positive on every edge, so no triangle flips: Floater 1997). Throws MeshError (not
/// one boundary loop, degenerate triangles) or SolverError.
Eigen::MatrixXd tutte_disk_map(const Mesh& surface, TutteWeights weights, const SolverOptions& solver = {});

/// Largest a such that every triangle of U + s D (U, D: |V| x 2) keeps a positive signed area
/// for all s in [0, a): the smallest positive root over triangles of the quadratic
/// area_t(s) = c + b s + q s^2; +infinity when no area reaches zero. U must be flip-free.
double max_flip_free_step(const Mesh& surface, const Eigen::MatrixXd& uv, const Eigen::MatrixXd& direction);

/// Called after every SLIM iteration with its number (1, 2, ...), the new UVs and E_SD.
using SlimObserver = std::function<void(int iteration, const Eigen::MatrixXd& uv, double energy)>;

struct SlimResult : SolveSummary {
  /// result.positions: the UVs; result.energy = result.integral_energy = E_SD
  /// (sum_t A_t (|J_t|^2 + |J_t^-1|^2), 4 x area for an isometry), element_energy its shares,
  /// variation_energy 0. energy_history: E_SD of the start and after every iteration.
  std::vector<double> step_lengths;  // accepted step a of every iteration
  std::vector<double> step_caps;     // min(1, 0.8 x largest flip-free step) of every iteration
  int analyses = 0;                  // symbolic analyses of the proxy system (1: pattern kept)
  /// Why the iteration stopped: "tolerance", "iterations" (a fixed count or the cap), or
  /// "no descent" (the proxy direction does not lower E_SD, or no Armijo step was found: the
  /// map is stationary to rounding, or beta > 0 bent the direction away).
  std::string stop_reason;
};

/// SLIM from a flip-free `start` (|V| x 2) with vertex `pinned` fixed where the start puts it
/// (E_SD is invariant under rigid motions; the proxy's kernel is the translations, so one pinned
/// vertex makes its system positive definite; the rotation is fixed by the start, as the
/// proxy's targets R_t carry it). The proxy is solved in the norm `norm` (a SmoothingNorm: beta > 0
/// smooths the weighted residuals (G_t U_t - B_t R_t) W_t across edges; the line search still
/// runs on the unsmoothed E_SD, so every accepted step lowers E_SD and keeps the map flip-free).
/// `iteration`: iterations >= 0 runs exactly that many (fewer only on "no descent"), otherwise
/// until |E_k-1 - E_k| / E_k < tolerance, at most max_iterations; on_iteration gets E_SD too.
/// Throws InvalidArgument (start of the wrong shape, flipped or degenerate in the start, pinned
/// vertex out of range) or SolverError (the proxy could not be factorised or solved). The
/// singular-pivot test of direct backends (DirectOptions::singular_pivot_ratio) is off for the
/// proxy: it is positive definite by construction, and its pivot ratio measures the spread of
/// the weights (1e-13 on a uniform Tutte map of a horse), not a kernel.
SlimResult minimize_slim(const Mesh& surface, const Eigen::MatrixXd& start, Index pinned, const SmoothingNorm& norm,
                         const SolverOptions& solver = {}, const LocalGlobalOptions& iteration = {},
                         const SlimObserver& observer = {});

}  // namespace sqe
