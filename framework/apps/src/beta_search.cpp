#include "sqe/apps/beta_search.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/problems.h"
#include "sqe/errors.h"

namespace sqe {

void check_beta_search(const BetaSearchOptions& options) {
  if (!(options.beta_max > 0.0 && options.beta_max < 1.0))
    throw InvalidArgument("beta search: beta_max must be in (0, 1), got " + std::to_string(options.beta_max));
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance))
    throw InvalidArgument("beta search: the tolerance must be a finite number > 0, got " + std::to_string(options.tolerance));
  for (size_t k = 0; k < options.bracket.size(); ++k) {
    const double b = options.bracket[k];
    if (!(b > 0.0) || (k > 0 && !(b > options.bracket[k - 1])))
      throw InvalidArgument("beta search: the bracket must be positive and increasing (entry " + std::to_string(k) + ": " +
                            std::to_string(b) + ")");
  }
}

BetaSearchResult search_beta(const std::function<BetaTrial(double beta)>& evaluate, const BetaSearchOptions& options) {
  check_beta_search(options);
  const auto start = std::chrono::steady_clock::now();
  BetaSearchResult out;
  // Runs a trial and says whether it is flip-free.
  auto flip_free = [&](double beta) {
    BetaTrial trial = evaluate(beta);
    trial.beta = beta;
    out.analyses += trial.analyses;
    out.factorizations += trial.factorizations;
    out.trials.push_back(trial);
    return trial.flips == 0;
  };
  auto choose = [&](size_t trial, BetaOutcome outcome) {
    out.chosen_trial = trial;
    out.beta = out.trials[trial].beta;
    out.outcome = outcome;
    out.seconds = seconds_since(start);
    return out;
  };
  if (flip_free(0.0)) return choose(0, BetaOutcome::flip_free);
  std::vector<double> betas;
  for (double b : options.bracket)
    if (b < options.beta_max) betas.push_back(b);
  betas.push_back(options.beta_max);
  double below = 0.0;  // the largest flipping beta under the first flip-free one
  std::optional<size_t> found;
  for (double b : betas) {
    if (flip_free(b)) {
      found = out.trials.size() - 1;
      break;
    }
    below = b;
  }
  if (!found) {
    // No trial is flip-free: least max distortion (NaN as +inf), then fewest flips, then least beta.
    auto key = [&](const BetaTrial& t) {
      const double d = std::isnan(t.max_distortion) ? std::numeric_limits<double>::infinity() : t.max_distortion;
      return std::make_tuple(d, t.flips, t.beta);
    };
    size_t best = 0;
    for (size_t k = 1; k < out.trials.size(); ++k)
      if (key(out.trials[k]) < key(out.trials[best])) best = k;
    return choose(best, BetaOutcome::min_distortion);
  }
  double above = out.trials[*found].beta;
  while (above - below > options.tolerance) {
    const double middle = 0.5 * (below + above);
    if (flip_free(middle)) {
      above = middle;
      found = out.trials.size() - 1;
    } else {
      below = middle;
    }
  }
  return choose(*found, BetaOutcome::flip_free);
}

namespace {

/// The search over one problem object of kind `Kind` (PlanarProblem, SurfaceProblem,
/// ParametrizationProblem): the first trial (beta = 0) builds it with `make`, every later one
/// sets its beta (the symbolic analysis kept: the norm keeps the facet pattern at beta = 0) and,
/// for a local/global energy, starts from the previous trial's result. `measure` fills a trial's
/// flips and distortion from its result; every trial's result is kept for the chosen one.
template <class Kind, class Result>
struct ProblemSearch {
  std::function<std::unique_ptr<Kind>()> make;
  std::function<void(const Result&, BetaTrial&)> measure;
  std::unique_ptr<Kind> problem;
  std::vector<Result> results;
  int analyses = 0, factorizations = 0;  // of the trials before

  BetaTrial operator()(double beta) {
    const auto start = std::chrono::steady_clock::now();
    BetaTrial trial;
    if (!problem) {
      problem = make();
    } else {
      problem->set_beta(beta);
      if (problem->iterates()) problem->set_start(results.back().result.positions);  // warm start
    }
    Result out = problem->solve();
    trial.analyses = problem->analysis_count() - analyses;
    trial.factorizations = problem->factorization_count() - factorizations;
    analyses = problem->analysis_count();
    factorizations = problem->factorization_count();
    if (problem->iterates()) {
      trial.iterations = out.iterations;
      trial.converged = out.converged;
    }
    measure(out, trial);
    trial.seconds = seconds_since(start);
    results.push_back(std::move(out));
    return trial;
  }
};

/// Norm options of the first trial: beta 0 with the facet pattern of every beta > 0, so that
/// one symbolic analysis serves all trials.
SmoothingNormOptions first_trial_norm(SmoothingNormOptions norm) {
  norm.beta = 0.0;
  norm.facet_pattern_at_zero = true;
  return norm;
}

}  // namespace

PlanarBetaSearch deform_planar_auto_beta(const Mesh& mesh, const HandleSet& handles, const PlanarDeformOptions& options,
                                         const BetaSearchOptions& search_options) {
  if (!mesh.is_planar()) throw MeshError("planar deformation needs a planar triangle mesh with 2 coordinates");
  if (!has_positions_of(handles, 2)) throw InvalidArgument("handles need one 2D position per vertex");
  if (options.regularizer != Regularizer::energy_smoothness)
    throw InvalidArgument("beta auto searches the beta of W_n: it needs the regularizer energy-smoothness, not " +
                          to_string(options.regularizer));
  const EnergyDescription description = find_energy(options.energy, MeshKind::planar);
  if (description.discretisation != Discretisation::per_element)
    throw InvalidArgument("beta auto is for the per-triangle energies (" + per_element_energy_names(MeshKind::planar) +
                          "), not " + options.energy);
  check_beta_search(search_options);
  PlanarDeformOptions first = options;
  first.norm = first_trial_norm(options.norm);
  ProblemSearch<PlanarProblem, PlanarDeformResult> trials;
  trials.make = [&] { return std::make_unique<PlanarProblem>(mesh, handles, first); };
  trials.measure = [](const PlanarDeformResult& out, BetaTrial& trial) {
    trial.flips = static_cast<long>(out.flipped.size());
    trial.max_distortion = out.distortion.isometric.max;
  };
  PlanarBetaSearch found;
  found.search = search_beta(std::ref(trials), search_options);
  found.search.distortion_metric = "isometric max";
  found.result = std::move(trials.results.at(found.search.chosen_trial));
  return found;
}

SurfaceBetaSearch deform_surface_auto_beta(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                                           const SurfaceDeformOptions& options, const BetaSearchOptions& search_options) {
  if (surface.simplex_size() != 3 || surface.dimension() != 3)
    throw MeshError("surface deformation needs a triangle mesh with 3 coordinates per vertex");
  if (!has_positions_of(hard, 3) || !has_positions_of(soft, 3))
    throw InvalidArgument("surface handles need one 3D position per vertex");
  if (!(options.soft_weight > 0.0)) throw InvalidArgument("soft handle weight must be > 0");
  const EnergyDescription description = find_energy(options.energy, MeshKind::surface);
  if (description.discretisation != Discretisation::per_element)
    throw InvalidArgument("beta auto is for the per-triangle surface energies (" +
                          per_element_energy_names(MeshKind::surface) + "), not " + options.energy);
  check_beta_search(search_options);
  SurfaceDeformOptions first = options;
  first.norm = first_trial_norm(options.norm);
  ProblemSearch<SurfaceProblem, SurfaceDeformResult> trials;
  trials.make = [&] { return std::make_unique<SurfaceProblem>(surface, hard, soft, first); };
  trials.measure = [&](const SurfaceDeformResult& out, BetaTrial& trial) {
    trial.flips = static_cast<long>(surface_flipped_triangles(surface, out.result.positions).size());
    trial.max_distortion = surface_distortion(surface, out.result.positions).isometric.max;
  };
  SurfaceBetaSearch found;
  found.search = search_beta(std::ref(trials), search_options);
  found.search.distortion_metric = "isometric max";
  found.result = std::move(trials.results.at(found.search.chosen_trial));
  return found;
}

ParametrizeBetaSearch parametrize_auto_beta(const Mesh& surface, const HandleSet* user_pins, const ParametrizeOptions& options,
                                            const BetaSearchOptions& search_options) {
  if (surface.simplex_size() != 3 || surface.dimension() != 3)
    throw MeshError("parametrisation needs a triangle mesh with 3 coordinates per vertex");
  check_disk_topology(surface);
  check_beta_search(search_options);
  if (options.method == ParametrizeMethod::slim)
    throw InvalidArgument("beta search: slim never flips (beta only smooths its proxy); search lscm or arap");
  const bool arap = options.method == ParametrizeMethod::arap;
  ParametrizeOptions first = options;
  first.norm = first_trial_norm(options.norm);
  ProblemSearch<ParametrizationProblem, ParametrizeResult> trials;
  trials.make = [&] { return std::make_unique<ParametrizationProblem>(surface, user_pins, first); };
  trials.measure = [arap](const ParametrizeResult& out, BetaTrial& trial) {
    trial.flips = static_cast<long>(out.flipped.size());
    trial.max_distortion = arap ? out.distortion.isometric.max : out.distortion.conformal.max;
  };
  ParametrizeBetaSearch found;
  found.search = search_beta(std::ref(trials), search_options);
  found.search.distortion_metric = arap ? "isometric max" : "conformal max";
  found.result = std::move(trials.results.at(found.search.chosen_trial));
  return found;
}

}  // namespace sqe
