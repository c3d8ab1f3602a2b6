#pragma once
// `--beta auto`: the smallest beta of W_n in [0, beta_max] whose result has no flipped element,
// for planar deformation, surface deformation and parametrisation; when no trial is flip-free,
// the trial of least maximum distortion.
//
// Trials: beta = 0 first (flip-free: done, one trial); then the bracket 0.05, 0.1, 0.2, 0.4, 0.8
// and beta_max until one is flip-free; then bisection between it and the flipping trial below it
// until they are `tolerance` apart. Flip-freeness need not be monotone in beta: bisection finds
// a flipping beta and a flip-free one `tolerance` apart, the smallest such pair of the bracket's
// first flip-free interval.
//
// The search keeps one problem object (sqe/apps/problems.h) over all trials: a trial at a new
// beta sets it (Problem::set_beta: a new SmoothingNorm, the kept minimizer refactorised with it).
// The first trial's norm has the facet pattern of every beta > 0 at beta = 0
// (SmoothingNormOptions::facet_pattern_at_zero), so all trials share one symbolic analysis.
// Local/global energies start every trial after the first from the previous trial's result (warm start)
// instead of their usual start (ASAP, LSCM, rigid fit), so a trial's result can differ from a
// run with that numeric beta by the local minimum the iteration settles in; linear energies
// give the same result either way.
#include <functional>
#include <string>
#include <vector>

#include "sqe/apps/option_names.h"
#include "sqe/apps/parametrization.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/surface_deformation.h"

namespace sqe {

struct BetaSearchOptions {
  /// Largest beta tried, in (0, 1).
  double beta_max = 0.9;
  /// Bisection ends when the flip-free beta and the flipping one below it are at most this far
  /// apart; > 0.
  double tolerance = 0.01;
  /// Betas tried after 0 in this order (increasing, > 0); those above beta_max are skipped and
  /// beta_max itself is tried last.
  std::vector<double> bracket = {0.05, 0.1, 0.2, 0.4, 0.8};
};

/// One trial of the search.
struct BetaTrial {
  double beta = 0;
  long flips = 0;              // flipped elements of the result
  double max_distortion = 0;   // the pipeline's metric (BetaSearchResult::distortion_metric)
  int iterations = 0;          // local/global steps (0 for linear energies)
  bool converged = true;
  int analyses = 0;            // symbolic analyses this trial ran (every stage)
  int factorizations = 0;      // numeric factorisations this trial ran
  double seconds = 0;          // wall time of the trial
};

struct BetaSearchResult {
  double beta = 0;                       // the chosen beta
  BetaOutcome outcome = BetaOutcome::flip_free;
  std::vector<BetaTrial> trials;         // in the order run
  size_t chosen_trial = 0;               // index into trials of the chosen beta
  int analyses = 0;                      // summed over the trials
  int factorizations = 0;                // summed over the trials
  std::string distortion_metric;         // e.g. "isometric max"
  double seconds = 0;                    // all trials
};

/// Throws InvalidArgument unless beta_max is in (0, 1), tolerance > 0 and the bracket is
/// increasing and positive.
void check_beta_search(const BetaSearchOptions& options);

/// The search over any pipeline: `evaluate(beta)` runs one trial and returns it (its `beta` is
/// overwritten with the argument). Returns the trials, the chosen beta and the outcome; analyses
/// and factorisations are the sums of the trials'. Throws InvalidArgument (options) and whatever
/// `evaluate` throws.
BetaSearchResult search_beta(const std::function<BetaTrial(double beta)>& evaluate, const BetaSearchOptions& options = {});

/// deform_planar with beta chosen by search_beta (options.norm.beta is ignored): flips are
/// flipped_triangles, the distortion metric is the isometric max. Energies asap, larap, poisson
/// and arap with the energy-smoothness regulariser; others throw InvalidArgument. Throws as
/// deform_planar otherwise.
struct PlanarBetaSearch {
  BetaSearchResult search;
  PlanarDeformResult result;  // of the chosen trial
};
PlanarBetaSearch deform_planar_auto_beta(const Mesh& planar_mesh, const HandleSet& handles,
                                         const PlanarDeformOptions& options, const BetaSearchOptions& search = {});

/// deform_surface with beta chosen by search_beta (options.norm.beta is ignored): flips are
/// surface_flipped_triangles, the metric the isometric max of surface_distortion. Energies arap
/// and arap-spokes; laplacian throws InvalidArgument.
struct SurfaceBetaSearch {
  BetaSearchResult search;
  SurfaceDeformResult result;  // of the chosen trial
};
SurfaceBetaSearch deform_surface_auto_beta(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                                           const SurfaceDeformOptions& options, const BetaSearchOptions& search = {});

/// parametrize with beta chosen by search_beta (options.norm.beta is ignored): flips are
/// uv_flipped_triangles, the metric the conformal max (lscm) or the isometric max (arap). ARAP
/// with the default pins keeps the first pin where the first trial's start put it. Throws
/// InvalidArgument for slim (it never flips).
struct ParametrizeBetaSearch {
  BetaSearchResult search;
  ParametrizeResult result;  // of the chosen trial
};
ParametrizeBetaSearch parametrize_auto_beta(const Mesh& surface, const HandleSet* pins, const ParametrizeOptions& options,
                                            const BetaSearchOptions& search = {});

}  // namespace sqe
