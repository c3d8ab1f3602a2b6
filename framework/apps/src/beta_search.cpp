#include "sqe/apps/beta_search.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/energies/arap_parametrization.h"
#include "sqe/energies/lscm.h"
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

/// One stage's minimizer kept over the trials: built at the first beta, refactorised with the
/// norm of every later one. Counts the analyses and factorisations of each trial.
class KeptMinimizer {
 public:
  /// Builds the minimizer for `norm` or refactorises it with it; adds this call's analyses and
  /// factorisations to `trial`. Throws SolverError "stage: why" when the factorisation fails.
  const EnergyMinimizer& at(const Energy& energy, const SmoothingNorm& norm, const VertexConstraints& constraints,
                            const SolverOptions& solver, BetaTrial& trial, const std::string& stage) {
    int analyses = 0, factorizations = 0;
    if (minimizer_) {
      analyses = minimizer_->problem().analysis_count();
      factorizations = minimizer_->problem().factorization_count();
      minimizer_->refactorize(norm);
    } else {
      minimizer_ = std::make_unique<EnergyMinimizer>(energy, norm, constraints, solver);
    }
    trial.analyses += minimizer_->problem().analysis_count() - analyses;
    trial.factorizations += minimizer_->problem().factorization_count() - factorizations;
    if (!minimizer_->factorization_status().success)
      throw SolverError(stage + ": " + minimizer_->factorization_status().message);
    return *minimizer_;
  }

 private:
  std::unique_ptr<EnergyMinimizer> minimizer_;
};

/// The W_n of every trial: the current one, replaced only after the minimizers refer to the next.
class TrialNorms {
 public:
  /// Every trial's W_n is `options` with the trial's beta.
  TrialNorms(const Mesh& mesh, const SmoothingNormOptions& options) : mesh_(mesh), options_(options) {}
  /// W_n of `beta`, kept with the previous one until the next call.
  const SmoothingNorm& next(double beta) {
    SmoothingNormOptions options = options_;
    options.beta = beta;
    options.facet_pattern_at_zero = true;  // one analysis for beta = 0 and every beta > 0
    previous_ = std::move(current_);
    current_ = std::make_unique<SmoothingNorm>(mesh_, options);
    return *current_;
  }

 private:
  const Mesh& mesh_;
  SmoothingNormOptions options_;
  std::unique_ptr<SmoothingNorm> current_, previous_;
};

/// The local/global steps of a trial's solve.
void note_iteration(BetaTrial& trial, const SolveSummary& summary) {
  trial.iterations = summary.iterations;
  trial.converged = summary.converged;
}

/// The chosen trial's result out of all kept ones, with the search.
template <typename Result>
Result take_chosen(std::vector<Result>& results, const BetaSearchResult& search) {
  return std::move(results.at(search.chosen_trial));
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
  const bool iterates = description.solve == EnergySolve::local_global;
  const std::string& stage = options.energy;
  const VertexConstraints constraints = VertexConstraints::of(handles);
  const auto energy = make_energy(description, mesh, options.energy_parameters);
  if (!iterates) check_targets_distinct(handles, energy->constrained_vertices_needed(), "handles", stage);
  TrialNorms norms(mesh, options.norm);
  KeptMinimizer kept;
  std::vector<PlanarDeformResult> results;

  auto evaluate = [&](double beta) {
    const auto start = std::chrono::steady_clock::now();
    BetaTrial trial;
    PlanarDeformResult out;
    const SmoothingNorm& norm = norms.next(beta);
    out.smoothing_norm_seconds = seconds_since(start);
    if (!iterates) {
      const EnergyMinimizer& minimizer = kept.at(*energy, norm, constraints, options.solver, trial, stage);
      solve_linear_into(out, minimizer, handles.positions, {}, stage);
    } else {
      Eigen::MatrixXd state;
      if (!results.empty()) {
        state = results.back().result.positions;  // warm start
      } else if (options.init != ArapStart::rest) {
        // The first trial starts as deform_planar does: the linear start of the same beta.
        const auto initial = make_linear_planar_energy(to_string(options.init), mesh);
        const std::string start_stage = stage + " start (" + to_string(options.init) + ")";
        check_targets_distinct(handles, initial->constrained_vertices_needed(), "handles", "the " + start_stage);
        KeptMinimizer once;
        const EnergyMinimizer& init = once.at(*initial, norm, constraints, options.solver, trial, start_stage);
        SolveSummary solved;
        solve_linear_into(solved, init, handles.positions, {}, start_stage);
        out.times += solved.times;
        state = solved.result.positions;
      } else {
        state = mesh.vertices;
        for (size_t h = 0; h < handles.vertices.size(); ++h) state.row(handles.vertices[h]) = handles.positions.row(static_cast<Index>(h));
      }
      const EnergyMinimizer& minimizer = kept.at(*energy, norm, constraints, options.solver, trial, stage + " global step");
      iterate_into(out, minimizer, state, handles.positions, {}, options.iteration, stage + " global step");
      note_iteration(trial, out);
    }
    out.flipped = flipped_triangles(mesh, out.result.positions);
    out.distortion = planar_distortion(mesh, out.result.positions);
    out.max_handle_residual = max_handle_residual(out.result.positions, handles);
    trial.flips = static_cast<long>(out.flipped.size());
    trial.max_distortion = out.distortion.isometric.max;
    trial.seconds = seconds_since(start);
    results.push_back(std::move(out));
    return trial;
  };
  PlanarBetaSearch found;
  found.search = search_beta(evaluate, search_options);
  found.search.distortion_metric = "isometric max";
  found.result = take_chosen(results, found.search);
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
  const auto energy = make_energy(description, surface, options.energy_parameters);
  const std::string stage = options.energy + " surface";
  const VertexConstraints constraints = VertexConstraints::of(hard, soft, options.soft_weight);
  TrialNorms norms(surface, options.norm);
  KeptMinimizer kept;
  std::vector<SurfaceDeformResult> results;

  auto evaluate = [&](double beta) {
    const auto start = std::chrono::steady_clock::now();
    BetaTrial trial;
    SurfaceDeformResult out;
    const SmoothingNorm& norm = norms.next(beta);
    const EnergyMinimizer& minimizer = kept.at(*energy, norm, constraints, options.solver, trial, stage);
    const Eigen::MatrixXd state =
        results.empty() ? deformation_start(surface, hard, soft, options.init) : results.back().result.positions;
    minimize_into(out, description.solve, minimizer, state, hard.positions, soft.positions, options.iteration, stage);
    note_iteration(trial, out);
    out.max_handle_residual =
        std::max(max_handle_residual(out.result.positions, hard), max_handle_residual(out.result.positions, soft));
    trial.flips = static_cast<long>(surface_flipped_triangles(surface, out.result.positions).size());
    trial.max_distortion = surface_distortion(surface, out.result.positions).isometric.max;
    trial.seconds = seconds_since(start);
    results.push_back(std::move(out));
    return trial;
  };
  SurfaceBetaSearch found;
  found.search = search_beta(evaluate, search_options);
  found.search.distortion_metric = "isometric max";
  found.result = take_chosen(results, found.search);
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
  const HandleSet pins = user_pins ? *user_pins : default_pins(surface);
  if (!has_positions_of(pins, 2)) throw InvalidArgument("pins need one (u, v) per vertex");
  const bool arap = options.method == ParametrizeMethod::arap;
  const LscmEnergy lscm(surface);
  const ArapParametrizationEnergy rigid(surface);
  if (!arap || options.init == ParametrizeStart::lscm)
    check_targets_distinct(pins, lscm.constrained_vertices_needed(), "pins", "lscm");
  const VertexConstraints lscm_constraints = VertexConstraints::of(pins);
  HandleSet arap_pins;  // fixed by the first trial (the default pins: the first, where its start put it)
  TrialNorms norms(surface, options.norm);
  KeptMinimizer kept_lscm, kept_arap;
  std::vector<ParametrizeResult> results;

  auto evaluate = [&](double beta) {
    const auto start = std::chrono::steady_clock::now();
    BetaTrial trial;
    ParametrizeResult out;
    out.pins = pins;
    const SmoothingNorm& norm = norms.next(beta);
    Eigen::MatrixXd state;
    const bool first = results.empty();
    if (!arap || (first && options.init == ParametrizeStart::lscm)) {
      const EnergyMinimizer& conformal = kept_lscm.at(lscm, norm, lscm_constraints, options.solver, trial, "lscm");
      MinimizerResult r = conformal.solve(pins.positions);
      if (!r.status.success) throw SolverError("lscm: " + r.status.message);
      out.times += conformal.setup_times();
      out.times += r.times;
      record_solver(out, conformal);
      state = r.positions;
      if (!arap) {
        out.result = std::move(r);
        out.energy_history = {out.result.energy};
      }
    }
    if (arap) {
      if (!first) {
        state = results.back().uv;  // warm start
      } else if (options.init == ParametrizeStart::harmonic) {
        state = harmonic_disk_map(surface, norm, options.solver);
        ++trial.analyses;  // its own minimizer: one analysis, one factorisation
        ++trial.factorizations;
      }
      if (first) {
        arap_pins = pins;
        if (!user_pins) {
          arap_pins.vertices.resize(1);
          arap_pins.positions = state.row(arap_pins.vertices[0]);
        }
      }
      const EnergyMinimizer& minimizer =
          kept_arap.at(rigid, norm, VertexConstraints::of(arap_pins), options.solver, trial, "arap");
      iterate_into(out, minimizer, state, arap_pins.positions, {}, options.iteration, "arap");
      note_iteration(trial, out);
      out.pins = arap_pins;
    }
    out.uv = out.result.positions;
    out.flipped = uv_flipped_triangles(surface, out.uv);
    out.distortion = uv_distortion(surface, out.uv);
    trial.flips = static_cast<long>(out.flipped.size());
    trial.max_distortion = arap ? out.distortion.isometric.max : out.distortion.conformal.max;
    trial.seconds = seconds_since(start);
    results.push_back(std::move(out));
    return trial;
  };
  ParametrizeBetaSearch found;
  found.search = search_beta(evaluate, search_options);
  found.search.distortion_metric = arap ? "isometric max" : "conformal max";
  found.result = take_chosen(results, found.search);
  return found;
}

}  // namespace sqe
