#include "sqe/local_global.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "sqe/coupled_local_step.h"
#include "sqe/errors.h"
#include "sqe/sparse_products.h"

namespace sqe {
namespace {

/// F = E u of positions x (|V| x d): n sites x target columns.
Eigen::MatrixXd times_of(const EnergyMinimizer& minimizer, const Eigen::MatrixXd& x) {
  return times(minimizer.energy_operator(), unknowns_from_positions(minimizer.energy(), x));
}

/// The energy_history entry of the last step evaluated up to `step` (the start always is).
double history_entry_of_step(const LocalGlobalResult& out, int step) {
  const auto after = std::upper_bound(out.energy_history_steps.begin(), out.energy_history_steps.end(), step);
  return out.energy_history[static_cast<size_t>(after - out.energy_history_steps.begin() - 1)];
}

}  // namespace

const char* to_string(LocalStep step) { return step == LocalStep::coupled ? "coupled" : "independent"; }

LocalStep parse_local_step(const std::string& name) {
  if (name == "independent") return LocalStep::independent;
  if (name == "coupled") return LocalStep::coupled;
  throw InvalidArgument("unknown local step '" + name + "' (choices: independent, coupled)");
}

LocalGlobalResult minimize_local_global(const EnergyMinimizer& minimizer, const Eigen::MatrixXd& start,
                                        const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions,
                                        const LocalGlobalOptions& options) {
  if (options.iterations < 0 && (!(options.tolerance > 0.0) || options.max_iterations < 1))
    throw InvalidArgument("local/global iteration needs a tolerance > 0 and max_iterations >= 1");
  if (options.sweeps < 1) throw InvalidArgument("local/global iteration needs sweeps >= 1, got " + std::to_string(options.sweeps));
  LocalGlobalResult out;
  out.local_step = options.local_step;
  // The coupled step at beta = 0 is the independent one: every site is its own block.
  std::optional<CoupledLocalStep> coupled;
  if (options.local_step == LocalStep::coupled) {
    coupled.emplace(minimizer.energy(), minimizer.norm());
    if (!coupled->couples_sites()) coupled.reset();
    // Its sweeps need every site's neighbours with their weights: the whole W_n.
    if (coupled && minimizer.norm().distributed_part())
      throw InvalidArgument("the coupled local step (beta > 0) is not supported on a mesh partitioned over " +
                            std::to_string(minimizer.norm().distributed_part()->size) +
                            " processes: use the independent one (--local-step independent)");
  }
  // The states between the start and the last need their energy for a tolerance, a callback
  // that reads it, and the best-step return of a step that is not a descent method (the
  // independent step with a norm coupling sites); the coupled step computes it anyway.
  const bool every_state = options.evaluate_every_iteration || options.iterations < 0 || options.on_iteration ||
                           options.keep_going || coupled || !minimizer.norm().integrates_by_measure();
  Eigen::MatrixXd state = start;
  const bool soft = !minimizer.constraints().soft_vertices.empty();
  // The energy plus the soft penalty of the positions: what the stopping rule compares.
  auto objective = [&](double energy, const Eigen::MatrixXd& positions) {
    return energy + (soft ? minimizer.soft_penalty(positions, soft_positions) : 0.0);
  };
  // One local step per iteration: the targets of a new state serve both its evaluation and the
  // next global step.
  StageTimes times;
  // The targets of state x: fitted to x alone (independent), or the coupled descent from the
  // better of the previous targets `from` (if any) and that fit. With `energy`, also
  // the energy of x against them (the stopping rule), in the same pass over the sites when the
  // norm allows it (EnergyMinimizer::targets_and_energy).
  auto local_step = [&](const Eigen::MatrixXd& x, const Eigen::MatrixXd* from, double* energy = nullptr) {
    const auto start = std::chrono::steady_clock::now();
    Eigen::MatrixXd c;
    if (coupled) {
      // Two starts of the descent: the previous targets (what makes the iteration monotone) and
      // the fit of every element to its own F (which can turn all targets at once, where
      // sweeps from the previous ones move them a neighbourhood at a time); the lower J wins.
      const Eigen::MatrixXd values = times_of(minimizer, x);
      c = minimizer.targets(x);
      coupled->sweep(values, x, c, options.sweeps);
      double lowest = minimizer.energy_with_targets(x, c);
      if (from) {
        Eigen::MatrixXd previous = *from;
        coupled->sweep(values, x, previous, options.sweeps);
        const double kept = minimizer.energy_with_targets(x, previous);
        if (kept <= lowest) {
          c = std::move(previous);
          lowest = kept;
        }
      }
      if (energy) *energy = lowest;
    } else {
      c = energy ? minimizer.targets_and_energy(x, *energy) : minimizer.targets(x);
    }
    times.assembly += seconds_since(start);
    return c;
  };
  Eigen::MatrixXd targets = local_step(state, nullptr);
  out.result = minimizer.evaluate_with_targets(state, targets);
  out.energy_history.push_back(objective(out.result.energy, state));
  out.energy_history_steps.push_back(0);
  const int cap = options.iterations >= 0 ? options.iterations : options.max_iterations;
  if (cap > 1) minimizer.prepare_repeated_solves();  // pays for itself from about the second solve
  out.converged = options.iterations >= 0;
  // The lowest objective of the states after a global step (the start need not meet the hard
  // constraints) and, once a later state is higher, that state and its targets.
  double best = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd best_state, best_targets;
  int run = 0;  // steps in a row whose objective rose
  // The states in between need their energy only (the stopping rule, the callback); the whole
  // evaluation (E_P, E_R, per-element energies) is made for the state the iteration ends in.
  bool evaluated = true;  // out.result is the evaluation of `state`
  for (int k = 0; k < cap; ++k) {
    MinimizerResult step = minimizer.solve_with_targets(targets, hard_positions, soft_positions, false, state);
    times.solve += step.times.solve;
    if (!step.status.success) {
      if (!evaluated) out.result = minimizer.evaluate_with_targets(state, targets);
      evaluated = true;
      out.result.status = step.status;
      out.converged = false;
      break;
    }
    Eigen::MatrixXd previous_state = std::move(state), previous_targets = std::move(targets);
    state = std::move(step.positions);
    const bool last = k + 1 == cap;
    // The last state gets the whole evaluation below; the ones before it their energy alone.
    double energy = 0.0;
    targets = local_step(state, &previous_targets, every_state && !last ? &energy : nullptr);
    ++out.iterations;
    evaluated = false;
    if (options.on_step) options.on_step(out.iterations);
    if (!every_state && !last) continue;
    const double before = out.energy_history.back();
    double after;
    if (last) {
      out.result = minimizer.evaluate_with_targets(state, targets);
      evaluated = true;
      after = objective(out.result.energy, state);
    } else {
      after = objective(energy, state);
    }
    out.energy_history.push_back(after);
    out.energy_history_steps.push_back(out.iterations);
    out.last_relative_decrease = (before - after) / std::max(std::abs(before), 1e-300);
    if (out.iterations > 1 && after > before) {
      ++out.increases;
      out.longest_increase_run = std::max(out.longest_increase_run, ++run);
    } else {
      run = 0;
    }
    if (after < best) {
      best = after;
      out.best_step = out.iterations;
      best_state.resize(0, 0);
      best_targets.resize(0, 0);
    } else if (out.best_step == out.iterations - 1 && every_state) {
      best_state = std::move(previous_state);  // the state before this step stays the best
      best_targets = std::move(previous_targets);
    }
    if (options.on_iteration) options.on_iteration(out.iterations, after);
    if (options.keep_going && !last && !options.keep_going(out.iterations, after)) {
      out.stopped = true;
      out.converged = false;
      break;
    }
    if (options.iterations < 0 && std::abs(before - after) <= options.tolerance * std::max(std::abs(before), 1e-300)) {
      out.converged = true;
      break;
    }
  }
  if (!evaluated) out.result = minimizer.evaluate_with_targets(state, targets);
  // An earlier state clearly lower than the last one is what the run returns.
  const double final_objective = out.energy_history.back();
  if (out.result.status.success && best_state.size() > 0 &&
      best < final_objective - options.tolerance * std::abs(final_objective)) {
    out.result = minimizer.evaluate_with_targets(best_state, best_targets);
  } else {
    out.best_step = out.iterations;
  }
  const Eigen::MatrixXd& returned = out.result.positions;
  out.fitted_objective = coupled ? objective(minimizer.energy_with_targets(returned, minimizer.targets(returned)), returned)
                                 : history_entry_of_step(out, out.best_step);
  out.result.times = times;
  return out;
}

void iterate_into(SolveSummary& out, const EnergyMinimizer& minimizer, const Eigen::MatrixXd& start,
                  const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions,
                  const LocalGlobalOptions& options, const std::string& stage, bool with_setup_times) {
  if (!minimizer.factorization_status().success) throw SolverError(stage + ": " + minimizer.factorization_status().message);
  LocalGlobalResult iterated = minimize_local_global(minimizer, start, hard_positions, soft_positions, options);
  if (!iterated.result.status.success) throw SolverError(stage + ": " + iterated.result.status.message);
  if (with_setup_times) out.times += minimizer.setup_times();
  out.times += iterated.result.times;
  out.result = std::move(iterated.result);
  out.energy_history = std::move(iterated.energy_history);
  out.energy_history_steps = std::move(iterated.energy_history_steps);
  out.iterations = iterated.iterations;
  out.converged = iterated.converged;
  out.stopped = iterated.stopped;
  out.best_step = iterated.best_step;
  out.increases = iterated.increases;
  out.longest_increase_run = iterated.longest_increase_run;
  out.last_relative_decrease = iterated.last_relative_decrease;
  out.local_step = iterated.local_step;
  out.fitted_objective = iterated.fitted_objective;
  out.start = start;
  record_solver(out, minimizer);
}

void record_solver(SolveSummary& out, const EnergyMinimizer& minimizer) {
  out.solver = minimizer.problem().solver().name();
  out.factorizations = minimizer.factorization_count();
  out.pivot_ratio = minimizer.factorization_status().pivot_ratio;
  out.factor_entries = minimizer.factorization_status().factor_entries;
}

}  // namespace sqe
