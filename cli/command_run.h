#pragma once
// The run sequence every command shares, written once. A command declares its options (a
// request struct bound to a RunOptions), its inputs and its outputs; the scaffold gives it the
// rest: the thread count, the solver configuration parsed once against the registry, the
// smoothing norm's options checked, the outputs claimed before any work, the input mesh read and
// validated (timed), the run named, the report's timings and configuration, and the commit of
// every output or none. What a command computes stays a function of its own that the scaffold
// does not see.
//
//     CommandRun run("deform", options);
//     run.limit_threads(r.threads);
//     const SolverOptions solver = run.solver(r.solver);
//     run.claim({{r.mesh_path, "mesh"}}, r.out_path, r.png_path, r.report_path);
//     const Mesh mesh = run.read_mesh(r.mesh_path, r.triangulate);
//     ... handles read ...  run.validated();
//     ... the solve ...
//     run.begin_writing();  write_mesh(run.outputs(), ...);  run.end_writing();
//     report["timings"] = run.timings(result.times);
//     run.commit(r.report_path, report);
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "report.h"
#include "run_options.h"
#include "sqe/io/atomic_file.h"
#include "sqe/io/mesh_io.h"
#include "sqe/linear_solver.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"
#include "sqe/smoothing_norm.h"

namespace sqe::cli {

class CommandRun {
 public:
  using Clock = std::chrono::steady_clock;

  /// Starts the run's clock. `options` are the command's, resolved; `command` names the run
  /// (name_run in report.h) and is the report's "command".
  CommandRun(std::string command, const RunOptions& options);
  CommandRun(const CommandRun&) = delete;
  CommandRun& operator=(const CommandRun&) = delete;

  /// --threads: checked (UsageError below 0), clamped to the hardware threads (a note) and
  /// written back as run; the limit holds as long as this run.
  void limit_threads(int& threads);
  /// --solver NAME[:key=value,...] parsed once against the solver registry (InvalidArgument
  /// naming the known solvers or options); `text` becomes the resolved form the report records.
  /// A solver that runs on several processes (petsc under mpirun) starts its runtime here; the
  /// processes other than rank 0 then print only errors and write nothing (see commit).
  SolverOptions solver(std::string& text);
  /// The processes of the run's solver: {0, 1} unless solver() named a distributed one.
  const SolverProcesses& processes() const { return processes_; }
  /// W_n's options from `beta` and --beta-normalization / --scale-invariant (InvalidArgument for
  /// an unknown normalisation or one that contradicts --scale-invariant), not yet checked: a
  /// command that checks other options first calls check_norm_options (sqe/smoothing_norm.h) after.
  static SmoothingNormOptions norm_options(double beta, const std::string& normalization, bool scale_invariant);
  /// The same, checked (check_norm_options: InvalidArgument for beta outside [0, 1)).
  static SmoothingNormOptions norm(double beta, const std::string& normalization, bool scale_invariant);

  /// This process's part of `mesh` when the run's solver runs on several processes (each process
  /// assembles its elements only): by the solver's element partitioner (sqe/element_partitioner.h;
  /// petsc: PETSc's MatPartitioning), else contiguous blocks (contiguous_mesh_part), for
  /// SmoothingNormOptions::part; null on one process. commit() reports the parts' figures.
  std::shared_ptr<const MeshPart> mesh_part(const Mesh& mesh);

  /// The run's outputs, committed together by commit().
  OutputFiles& outputs() { return outputs_; }
  /// Claims the outputs before any work (claim_outputs in report.h on this run's files).
  void claim(const std::vector<std::pair<std::string, std::string>>& inputs, const std::string& out,
             const std::string& png, const std::string& report);

  /// The input mesh at `path` (read_input_mesh), read and validated (validate_mesh naming
  /// `path`): the read is timed as "read", the validation as "validate" until validated().
  /// Throws what they throw.
  Mesh read_mesh(const std::string& path, bool triangulate, const ValidationOptions& validation = {});
  /// read_mesh with what else the reader returned (notes, a tet file's own triangles).
  ReadResult read(const std::string& path, bool triangulate, const ValidationOptions& validation = {});
  /// read_mesh, with the mesh's interior facets the validation built (validated_interior_facets)
  /// in `facets`, for the topology checks after it.
  Mesh read_mesh(const std::string& path, bool triangulate, InteriorFacets& facets);
  /// Ends the "validate" time (the mesh and what is read against it, e.g. handles, checked).
  void validated();

  /// Names the run from the options as they are now: before the first output is written.
  void name();
  /// Names the run (unless name() did, before outputs written during the solve) and starts the
  /// "write" time; end_writing() ends it.
  void begin_writing();
  void end_writing();

  double read_seconds() const { return read_seconds_; }
  double validate_seconds() const { return validate_seconds_; }
  double write_seconds() const { return write_seconds_; }
  /// Seconds since the run started.
  double elapsed() const;
  /// The report's "timings" (timings_json in report.h): read, validate, the solve's `stages`,
  /// write and the total until now.
  Json timings(const StageTimes& stages) const;
  /// The resolved options (RunOptions::config): the report's "config", a run file of this run.
  Json config() const { return options_.config(); }

  /// Writes `report` to `report_path` (when not empty) as the last output, naming the others,
  /// and renames every output into place together (OutputFiles::commit). The report gains
  /// "processes" (P) when the solver is a distributed one. On a rank other than 0 nothing is
  /// written: its temporaries are removed and rank 0's files are the run's. After mesh_part the
  /// report gains "partition": the rule and, per rank, the elements owned, the ghost elements,
  /// the nonzeros of its share of the factorised matrix, its assembly and set-up seconds and
  /// its peak resident memory (gathered from every process: a collective call).
  void commit(const std::string& report_path, const Json& report);

 private:
  ReadResult read(const std::string& path, bool triangulate, const ValidationOptions& validation, InteriorFacets& facets);

  std::string command_;
  const RunOptions& options_;
  Clock::time_point start_, phase_;
  std::optional<ThreadLimit> threads_;
  SolverProcesses processes_;
  std::shared_ptr<const MeshPart> part_;  // mesh_part's, null on one process
  std::string solver_name_;              // solver()'s registry name
  std::string partitioner_;              // how part_ was made: the partitioner's name or "contiguous"
  OutputFiles outputs_;
  double read_seconds_ = 0, validate_seconds_ = 0, write_seconds_ = 0;
};

/// True on the process that prints the run's summary and writes its outputs: rank 0 of the run's
/// solver (always, without a distributed solver).
bool prints_summary();

/// A subcommand whose options are declared once on a RunOptions (flags, run-file keys and the
/// report's config): `bind` declares them on a `Request`, `execute` runs with them resolved. A run
/// that returns exits with 0; its errors are thrown (UsageError: 2, sqe::Error: 1). The request
/// names its subcommand: `Request::command` and `Request::summary` (the line of --help).
template <typename Request>
class DeclaredCommand : public Command {
 public:
  using Bind = void (*)(RunOptions&, Request&);
  using Execute = void (*)(Request&, RunOptions&);
  DeclaredCommand(CLI::App& program, Bind bind, Execute execute, bool allow_extras)
      : app_(program.add_subcommand(Request::command, Request::summary)), options_(app_), execute_(execute) {
    bind(options_, request_);
    // Left-overs are refused by RunOptions::resolve in the program's words.
    if (allow_extras) app_->allow_extras();
  }
  int run() override {
    options_.resolve();
    execute_(request_, options_);
    return 0;
  }
  const CLI::App& app() const override { return *app_; }

 private:
  CLI::App* app_;
  RunOptions options_;
  Request request_;
  Execute execute_;
};

/// The Command of `Request::command`: `bind` declares its options, `execute` is its work. Without
/// `allow_extras` CLI11 itself refuses arguments it does not know.
template <typename Request>
std::unique_ptr<Command> declared_command(CLI::App& program, void (*bind)(RunOptions&, Request&),
                                          void (*execute)(Request&, RunOptions&), bool allow_extras = true) {
  return std::make_unique<DeclaredCommand<Request>>(program, bind, execute, allow_extras);
}

}  // namespace sqe::cli
