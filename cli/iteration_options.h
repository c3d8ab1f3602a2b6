#pragma once
// The options of a local/global run, the same for every command that iterates: the stopping rule
// (--iterations, or --tolerance and --max-iterations), the local step (--local-step, --sweeps)
// and the progress line.
#include <string>

#include "run_options.h"
#include "sqe/local_global.h"

namespace sqe::cli {

/// The help of --local-step and --sweeps, the same for every command.
extern const char* const kLocalStepHelp;
extern const char* const kSweepsHelp;

/// An ARAP stopping rule, checked before any work: with `iterations` < 0 (iterate to the
/// tolerance) the tolerance must be finite and > 0 and the cap >= 1 (InvalidArgument).
void check_stopping_rule(int iterations, double tolerance, int max_iterations);

/// The local step of a local/global run: `local_step` a LocalStep name (InvalidArgument
/// otherwise), `sweeps` in [1, 100] (InvalidArgument otherwise); sets both in `iteration`.
void apply_local_step(LocalGlobalOptions& iteration, const std::string& local_step, int sweeps);

/// The iteration of --iterations K (>= 0: exactly K steps; -1: until --tolerance, at most
/// --max-iterations), its local step (apply_local_step) and its progress line, shown as
/// `stage` (iteration_progress in progress.h). The stopping rule is not checked here.
LocalGlobalOptions local_global_options(const std::string& stage, int iterations, double tolerance,
                                        int max_iterations, const std::string& local_step, int sweeps);

/// The progress line and --time-limit of `iteration`'s stopping rule, shown as `stage`: with a
/// fixed number of steps through on_step (the objective left out, so the states in between are
/// not evaluated for it), with a tolerance through on_iteration.
void set_progress(LocalGlobalOptions& iteration, const std::string& stage);

/// The stopping and local-step keys that take part in an iterating run's config: --sweeps only
/// with the coupled local step (refused otherwise), --iterations or else --tolerance and
/// --max-iterations (the other left out).
void keep_stopping_keys(RunOptions& options, int iterations, const std::string& local_step);

}  // namespace sqe::cli
