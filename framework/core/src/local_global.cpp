#include "sqe/local_global.h"

#include <chrono>
#include <cmath>

#include "sqe/errors.h"

namespace sqe {

LocalGlobalResult minimize_local_global(const EnergyMinimizer& minimizer, const Eigen::MatrixXd& start,
                                        const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions,
                                        const LocalGlobalOptions& options) {
  if (options.iterations < 0 && (!(options.tolerance > 0.0) || options.max_iterations < 1))
    throw InvalidArgument("local/global iteration needs a tolerance > 0 and max_iterations >= 1");
  if (!options.evaluate_every_iteration && (options.iterations < 0 || options.on_iteration))
    throw InvalidArgument(
        "evaluate_every_iteration = false needs a fixed number of iterations and no on_iteration callback "
        "(the stopping rule and the callback need every state's energy)");
  LocalGlobalResult out;
  Eigen::MatrixXd state = start;
  const bool soft = !minimizer.constraints().soft_vertices.empty();
  // The energy plus the soft penalty of the positions: what the stopping rule compares.
  auto objective = [&](double energy, const Eigen::MatrixXd& positions) {
    return energy + (soft ? minimizer.soft_penalty(positions, soft_positions) : 0.0);
  };
  // One local step per iteration: the targets of a new state serve both its evaluation and the
  // next global step.
  StageTimes times;
  // With `energy`, also the energy of x against its targets (the stopping rule), in the same
  // pass over the sites when the norm allows it (EnergyMinimizer::targets_and_energy).
  auto local_step = [&](const Eigen::MatrixXd& x, double* energy = nullptr) {
    const auto start = std::chrono::steady_clock::now();
    Eigen::MatrixXd c = energy ? minimizer.targets_and_energy(x, *energy) : minimizer.targets(x);
    times.assembly += seconds_since(start);
    return c;
  };
  Eigen::MatrixXd targets = local_step(state);
  out.result = minimizer.evaluate_with_targets(state, targets);
  out.energy_history.push_back(objective(out.result.energy, state));
  const int cap = options.iterations >= 0 ? options.iterations : options.max_iterations;
  if (cap > 1) minimizer.prepare_repeated_solves();  // pays for itself from about the second solve
  out.converged = options.iterations >= 0;
  // The states in between need their energy only (the stopping rule, the callback); the whole
  // evaluation (E_P, E_R, per-element energies) is made for the state the iteration ends in.
  bool evaluated = true;  // out.result is the evaluation of `state`
  for (int k = 0; k < cap; ++k) {
    const MinimizerResult step = minimizer.solve_with_targets(targets, hard_positions, soft_positions, false, state);
    times.solve += step.times.solve;
    if (!step.status.success) {
      if (!evaluated) out.result = minimizer.evaluate_with_targets(state, targets);
      evaluated = true;
      out.result.status = step.status;
      out.converged = false;
      break;
    }
    state = step.positions;
    const bool last = k + 1 == cap;
    // The last state gets the whole evaluation below; the ones before it their energy alone.
    double energy = 0.0;
    targets = local_step(state, options.evaluate_every_iteration && !last ? &energy : nullptr);
    ++out.iterations;
    evaluated = false;
    if (!options.evaluate_every_iteration && !last) continue;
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
    if (options.on_iteration) options.on_iteration(out.iterations, after);
    if (options.iterations < 0 && std::abs(before - after) <= options.tolerance * std::max(std::abs(before), 1e-300)) {
      out.converged = true;
      break;
    }
  }
  if (!evaluated) out.result = minimizer.evaluate_with_targets(state, targets);
  out.result.times = times;
  return out;
}

void iterate_into(SolveSummary& out, const EnergyMinimizer& minimizer, const Eigen::MatrixXd& start,
                  const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions,
                  const LocalGlobalOptions& options, const std::string& stage) {
  if (!minimizer.factorization_status().success) throw SolverError(stage + ": " + minimizer.factorization_status().message);
  LocalGlobalResult iterated = minimize_local_global(minimizer, start, hard_positions, soft_positions, options);
  if (!iterated.result.status.success) throw SolverError(stage + ": " + iterated.result.status.message);
  out.times += minimizer.setup_times();
  out.times += iterated.result.times;
  out.result = std::move(iterated.result);
  out.energy_history = std::move(iterated.energy_history);
  out.iterations = iterated.iterations;
  out.converged = iterated.converged;
  record_solver(out, minimizer);
}

void record_solver(SolveSummary& out, const EnergyMinimizer& minimizer) {
  out.solver = minimizer.problem().solver().name();
  out.factorizations = minimizer.problem().factorization_count();
  out.pivot_ratio = minimizer.factorization_status().pivot_ratio;
}

}  // namespace sqe
