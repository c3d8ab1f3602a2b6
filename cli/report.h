#pragma once
// The pieces every JSON report shares (nlohmann-json, keys in insertion order).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "run_options.h"
#include "sqe/apps/beta_search.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/io/atomic_file.h"
#include "sqe/local_global.h"

namespace sqe::cli {

/// How many flipped element indices a report lists without --report-elements (a large run must
/// not write megabytes of indices by default; the mesh output has them as a field).
constexpr size_t kFlippedListed = 20;

/// {"min", "mean", "max"} of a summary.
Json summary_json(const Summary& s);

/// The keys every report shares: E_P, E_R, E, flips, flipped (the first kFlippedListed, all
/// with `all_elements`), element_energy (only with `all_elements`), vertices, triangles,
/// iterations, converged, energy_history, solver, factorizations, threads, appended to `report`.
void add_solve_keys(Json& report, const SolveSummary& solved, const Mesh& mesh, const std::vector<Index>& flipped,
                    bool all_elements);

/// The "timings" object of every report (seconds).
Json timings_json(double read, double validate, const StageTimes& stages, double write, double total);

/// Names the run of `files` (OutputFiles::name_run) after its inputs were added: from `command`
/// and the resolved options without the output paths, thread count and log level (they do not
/// change what is computed), so equal runs carry equal ids. Returns the id.
std::string name_run(OutputFiles& files, const std::string& command, const RunOptions& options);

/// Writes `report` (pretty-printed) atomically to `path`, with the program's version as its
/// first key, "version".
void write_report(const std::string& path, const Json& report);
/// The same, as one output of `files` (in place at files.commit()), written after the run's other
/// outputs: "run" (the id of files.run_id(), when named) and "outputs" (every output written so
/// far: path, role, sha256, bytes) are added, so a report names the files it belongs to.
void write_report(OutputFiles& files, const std::string& path, const Json& report);

/// Claims a command's outputs before any work, so a bad one fails in a second and not after the
/// solve: `inputs` (path, role; empty paths skipped) may not be overwritten, `out` must have a
/// mesh extension, `png` .png or .svg, and every non-empty one must be creatable in its folder
/// and distinct from the others. Throws InvalidArgument naming the path and its option.
void claim_outputs(OutputFiles& files, const std::vector<std::pair<std::string, std::string>>& inputs,
                   const std::string& out, const std::string& png, const std::string& report);

/// --threads checked (UsageError below 0) and clamped to the hardware threads, with a note.
/// Returns the count to run with (0: all cores).
int checked_thread_count(int requested);

/// " WARNING: ..." when a result should not pass as one unremarked: `flips` flipped elements,
/// a non-finite distortion measure, or an iteration that stopped before its tolerance;
/// "" otherwise.
std::string result_warning(size_t flips, Index elements, bool finite_distortion, bool converged);

/// 1 for every element in `flipped`, 0 elsewhere: the "flipped" face field of mesh outputs.
Eigen::VectorXd flipped_field(const std::vector<Index>& flipped, Index element_count);

/// The summary line's iteration part: "" for linear solves, " iterations=K" for a local/global
/// run, plus " (stopped at the cap of N steps before the tolerance)" when it did not converge,
/// " returned step B" when an earlier state was lower than the last one, and " (objective rose
/// in R steps in a row)" when it rose in 3 or more consecutive steps.
std::string iteration_note(const SolveSummary& solved, const LocalGlobalOptions& iteration, bool iterative);

/// A solve's result and, with --beta auto, the search that chose its beta.
template <typename Result>
struct Solved {
  Result result;
  std::optional<BetaSearchResult> search;
};
/// The Solved of a beta search (PlanarBetaSearch, SurfaceBetaSearch, ParametrizeBetaSearch).
template <typename Found>
auto searched(Found found) {
  return Solved<decltype(found.result)>{std::move(found.result), std::move(found.search)};
}

/// The "beta_search" object of a `--beta auto` report: outcome, beta, distortion_metric,
/// analyses, factorizations, seconds, beta_max, tolerance and every trial (beta, flips,
/// max_distortion, iterations, converged, analyses, factorizations, seconds).
Json beta_search_json(const BetaSearchResult& search, const BetaSearchOptions& options);

/// The summary line's part of a `--beta auto` run: " (beta auto: flip-free, 9 trials, 2 analyses)".
std::string beta_search_note(const BetaSearchResult& search);

/// BetaSearchOptions from --beta-max and --beta-tolerance, checked (InvalidArgument).
BetaSearchOptions beta_search_options(double beta_max, double tolerance);

/// Ends the progress line of a finished solve (end_terminal_progress in progress.h) and logs its
/// per-iteration progress (debug level: --verbose) and stage timings.
void log_solve(const std::string& what, const SolveSummary& solved);

}  // namespace sqe::cli
