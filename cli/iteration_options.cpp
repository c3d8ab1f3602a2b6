#include "iteration_options.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "progress.h"
#include "sqe/errors.h"

namespace sqe::cli {

const char* const kLocalStepHelp =
    "local/global: independent (the paper's: each rotation fitted to its own element) or coupled (each rotation "
    "the best given its neighbours' in W_n: the energy decreases at every step for any beta)";
const char* const kSweepsHelp = "--local-step coupled: passes over the elements per local step, in [1, 100]";

void check_stopping_rule(int iterations, double tolerance, int max_iterations) {
  if (iterations >= 0) return;
  if (!(std::isfinite(tolerance) && tolerance > 0))
    throw InvalidArgument(fmt::format("--tolerance must be a finite number > 0, got {}", tolerance));
  if (max_iterations < 1) throw InvalidArgument(fmt::format("--max-iterations must be >= 1, got {}", max_iterations));
}

void apply_local_step(LocalGlobalOptions& iteration, const std::string& local_step, int sweeps) {
  iteration.local_step = parse_local_step(local_step);
  if (sweeps < 1 || sweeps > 100) throw InvalidArgument(fmt::format("--sweeps must be in [1, 100], got {}", sweeps));
  iteration.sweeps = sweeps;
}

void set_progress(LocalGlobalOptions& iteration, const std::string& stage) {
  const bool tolerance_ends = iteration.iterations < 0;
  auto progress = iteration_progress(stage, tolerance_ends ? iteration.max_iterations : iteration.iterations, tolerance_ends);
  // A fixed number of steps: the progress line counts them, so the states in between need no
  // evaluation (LocalGlobalOptions::evaluate_every_iteration); a tolerance evaluates them anyway.
  if (tolerance_ends) {
    iteration.on_iteration = std::move(progress);
  } else {
    iteration.on_step = [progress = std::move(progress)](int step) { progress(step, kUnknownObjective); };
  }
}

LocalGlobalOptions local_global_options(const std::string& stage, int iterations, double tolerance,
                                        int max_iterations, const std::string& local_step, int sweeps) {
  LocalGlobalOptions iteration;
  iteration.iterations = iterations;
  iteration.tolerance = tolerance;
  iteration.max_iterations = max_iterations;
  set_progress(iteration, stage);
  apply_local_step(iteration, local_step, sweeps);
  return iteration;
}

void keep_stopping_keys(RunOptions& options, int iterations, const std::string& local_step) {
  if (local_step != "coupled") options.refuse("sweeps", "with --local-step " + local_step + " (only the coupled step sweeps)");
  if (iterations >= 0) {
    options.omit("tolerance");
    options.omit("max-iterations");
  } else {
    options.omit("iterations");
  }
}

}  // namespace sqe::cli
