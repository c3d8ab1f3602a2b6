#pragma once
// Local/global iteration (sec. 5.2): targets from the current state (local step, in parallel
// through assemble_target), then one back-substitution with the kept factorisation (global step).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sqe/energy_minimizer.h"

namespace sqe {

/// How the local step fits the targets (docs/local-global.md).
enum class LocalStep {
  /// The paper's (sec. 5.2): every target fitted to its own element's deformation gradient.
  /// Minimises the energy over the targets only when W_n weights each element alone (beta = 0);
  /// for beta > 0 the iteration is not a descent method.
  independent,
  /// Every target the best for J(u, c) = ||E u - c||^2_{W_n} given its neighbours' targets
  /// (CoupledLocalStep), in `sweeps` passes: J never increases, at any beta. At beta = 0 it is
  /// the independent step, bit for bit. Needs an energy with target projections
  /// (Energy::has_target_projection) and a SmoothingNorm.
  coupled,
};

struct LocalGlobalOptions {
  /// >= 0: run exactly this many local/global steps after the start. < 0: iterate until the
  /// relative change of the energy falls below `tolerance`, at most `max_iterations` steps.
  int iterations = -1;
  double tolerance = 1e-8;
  int max_iterations = 1000;
  /// Called after every step with the number of steps done and the objective (progress
  /// reporting); empty: nothing is called. Runs on the calling thread. Needs every state's
  /// energy: set, every state is evaluated.
  std::function<void(int iteration, double objective)> on_iteration;
  /// Called after every step with the number of steps done (before on_iteration): progress and
  /// time limits that need no energy, so they do not make the iteration evaluate the states in
  /// between. Empty: nothing is called. Runs on the calling thread.
  std::function<void(int iteration)> on_step;
  /// Asked after every step but the last (after on_iteration) with the steps done and the
  /// objective; returning false ends the iteration there: the result holds the best state so far and says
  /// `stopped`. Empty: never stops early. Runs on the calling thread. Needs every state's energy.
  std::function<bool(int iteration, double objective)> keep_going;
  /// false (the default): evaluate the states something needs and no others. The start and the
  /// final state always; the states in between when a tolerance ends the run (the independent
  /// step then has their energy from its own pass over the sites where the norm weights each
  /// site alone), when on_iteration or keep_going is set, when the step is not a descent method
  /// (the independent step with a norm coupling sites, beta > 0: the best-step return compares
  /// them) and with the coupled step (it computes them anyway). So a fixed number of independent
  /// steps at beta = 0 evaluates the start and the final state only, what CGAL's deform(N, 0)
  /// does; energy_history_steps says which steps energy_history holds. The positions are the
  /// same bits as with true: only a step that is not a descent method can return an earlier
  /// state, and those are evaluated. true: every state evaluated (the curve of the energy, say
  /// for a comparison with a reference optimum).
  bool evaluate_every_iteration = false;
  LocalStep local_step = LocalStep::independent;
  /// Coupled local step: passes over the elements per iteration, >= 1.
  int sweeps = 1;
};

struct LocalGlobalResult {
  /// Final positions and their energies, evaluated with the targets of the final state.
  MinimizerResult result;
  /// Objective of the start and of the steps evaluated (LocalGlobalOptions::
  /// evaluate_every_iteration: every step, or the start and the last only): the energy with
  /// the targets of its own state plus the soft-constraint penalty (the quantity every step can
  /// only lower for beta = 0).
  std::vector<double> energy_history;
  /// The step of every entry of energy_history (0: the start), increasing.
  std::vector<int> energy_history_steps;
  int iterations = 0;
  /// Tolerance reached (always true for a fixed number of iterations that all succeeded).
  bool converged = false;
  /// LocalGlobalOptions::keep_going returned false: the iteration ended before its rule said so.
  bool stopped = false;
  /// The step whose state `result` holds: the lowest objective of energy_history after the
  /// start (which need not meet the hard constraints). It is the last step (== iterations)
  /// unless an earlier step's objective is lower than the last one's by more than the tolerance
  /// (relative): then that state is returned.
  int best_step = 0;
  /// Entries of energy_history after the first step's whose objective rose, and the longest run of
  /// them in a row (over the steps evaluated).
  int increases = 0;
  int longest_increase_run = 0;
  /// (before - after) / |before| of the last two entries of energy_history (the last step when
  /// every step is evaluated); 0 without steps.
  double last_relative_decrease = 0;
  /// The objective of the returned state with every target fitted to its own element (the
  /// independent local step's objective, ||F - R(F)||^2_{W_n} for ARAP, plus the soft penalty):
  /// one measure for both local steps.
  double fitted_objective = 0;
  /// The local step that ran (coupled at beta = 0 runs as the independent one, bit for bit,
  /// and is still reported as coupled).
  LocalStep local_step = LocalStep::independent;
  /// The objective is J(u, c) with the iteration's own targets (coupled) or the energy with the
  /// targets fitted to each state (independent).
  bool returned_best() const { return best_step != iterations; }
};

/// "independent" or "coupled".
const char* to_string(LocalStep step);
/// The LocalStep of a name; throws InvalidArgument naming the choices otherwise.
LocalStep parse_local_step(const std::string& name);

/// Runs the iteration from `start` (|V| x d) with the minimizer's factorisation; hard and soft
/// positions as in EnergyMinimizer::solve. A failed solve ends the iteration; its status is in
/// result.status. Throws InvalidArgument for bad options or shapes.
LocalGlobalResult minimize_local_global(const EnergyMinimizer& minimizer, const Eigen::MatrixXd& start,
                                        const Eigen::MatrixXd& hard_positions,
                                        const Eigen::MatrixXd& soft_positions = Eigen::MatrixXd(),
                                        const LocalGlobalOptions& options = {});

/// What the applications (planar and surface deformation, parametrisation) report of a solve.
struct SolveSummary {
  MinimizerResult result;              // positions and energies
  std::vector<double> energy_history;  // iterative methods: the objective at the start and after the steps evaluated
  std::vector<int> energy_history_steps;  // local/global methods: the step of each entry (0: the start)
  int iterations = 0;                  // local/global steps run
  bool converged = true;
  bool stopped = false;                // a progress callback ended the solve early
  int best_step = 0;                   // iterative methods: the step whose state `result` holds
  int increases = 0;                   // iterative methods: steps whose objective rose
  int longest_increase_run = 0;        // ... and the longest run of them
  double last_relative_decrease = 0;   // iterative methods: of the last step
  double fitted_objective = 0;         // local/global methods: LocalGlobalResult::fitted_objective
  std::optional<LocalStep> local_step; // local/global methods: the local step that ran
  Eigen::MatrixXd start;               // local/global methods: the state the iteration started from
  std::string solver;                  // backend that ran
  int factorizations = 0;              // numeric factorisations of the last system (1)
  std::optional<double> pivot_ratio;   // direct backends: min D / max D of the last factorisation
  std::optional<long long> factor_entries;  // direct backends: SolverStatus::factor_entries of it
  StageTimes times;                    // all stages summed
};

/// The local/global fields of `solved`, when it ran a local step, into a report keyed by
/// strings (the program's JSON report, the Python report dict): local_step, best_step,
/// last_step, increases, longest_increase_run, last_relative_decrease, fitted_objective,
/// energy_history_steps.
template <class Report>
void put_local_step_fields(Report& report, const SolveSummary& solved) {
  if (!solved.local_step) return;
  report["local_step"] = to_string(*solved.local_step);
  report["best_step"] = solved.best_step;
  report["last_step"] = solved.iterations;
  report["increases"] = solved.increases;
  report["longest_increase_run"] = solved.longest_increase_run;
  report["last_relative_decrease"] = solved.last_relative_decrease;
  report["fitted_objective"] = solved.fitted_objective;
  report["energy_history_steps"] = solved.energy_history_steps;
}

/// Records which backend solved `minimizer`'s system in `out`: solver, factorizations, pivot_ratio,
/// factor_entries.
void record_solver(SolveSummary& out, const EnergyMinimizer& minimizer);

/// Runs minimize_local_global with `minimizer` and records it in `out` (times add up, the
/// minimizer's set-up included unless `with_setup_times` is false: a system solved before).
/// Throws SolverError "stage: why" when the factorisation or a solve fails.
void iterate_into(SolveSummary& out, const EnergyMinimizer& minimizer, const Eigen::MatrixXd& start,
                  const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions,
                  const LocalGlobalOptions& options, const std::string& stage, bool with_setup_times = true);

}  // namespace sqe
