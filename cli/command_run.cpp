#include "command_run.h"

#include "beta_normalization_option.h"
#include "input_mesh.h"
#include <spdlog/spdlog.h>

#include "sqe/energy_minimizer.h"

namespace sqe::cli {
namespace {
int summary_rank = 0;  // the rank of this process in the latest run's solver
}  // namespace

bool prints_summary() { return summary_rank == 0; }

CommandRun::CommandRun(std::string command, const RunOptions& options)
    : command_(std::move(command)), options_(options), start_(Clock::now()), phase_(start_) {}

void CommandRun::limit_threads(int& threads) {
  threads = checked_thread_count(threads);
  threads_.emplace(threads);
}

SolverOptions CommandRun::solver(std::string& text) {
  SolverOptions solver = parse_registered_solver_config(text);
  text = solver_config_string(solver);
  processes_ = linear_solver_processes(solver.name);
  summary_rank = processes_.rank;
  if (processes_.rank != 0) spdlog::set_level(spdlog::level::err);
  return solver;
}

SmoothingNormOptions CommandRun::norm_options(double beta, const std::string& normalization, bool scale_invariant) {
  SmoothingNormOptions norm;
  norm.beta = beta;
  norm.normalization = resolve_beta_normalization(normalization, scale_invariant);
  return norm;
}

SmoothingNormOptions CommandRun::norm(double beta, const std::string& normalization, bool scale_invariant) {
  const SmoothingNormOptions options = norm_options(beta, normalization, scale_invariant);
  check_norm_options(options);
  return options;
}

void CommandRun::claim(const std::vector<std::pair<std::string, std::string>>& inputs, const std::string& out,
                       const std::string& png, const std::string& report) {
  claim_outputs(outputs_, inputs, out, png, report);
}

ReadResult CommandRun::read(const std::string& path, bool triangulate, const ValidationOptions& validation) {
  InteriorFacets facets;
  return read(path, triangulate, validation, facets);
}

ReadResult CommandRun::read(const std::string& path, bool triangulate, const ValidationOptions& validation,
                            InteriorFacets& facets) {
  auto t = Clock::now();
  ReadResult read = read_input_mesh(path, triangulate);
  read_seconds_ = seconds_since(t);
  phase_ = Clock::now();
  facets = validated_interior_facets(read.mesh, path, validation);
  return read;
}

Mesh CommandRun::read_mesh(const std::string& path, bool triangulate, InteriorFacets& facets) {
  return std::move(read(path, triangulate, {}, facets).mesh);
}

Mesh CommandRun::read_mesh(const std::string& path, bool triangulate, const ValidationOptions& validation) {
  return std::move(read(path, triangulate, validation).mesh);
}

void CommandRun::validated() { validate_seconds_ = seconds_since(phase_); }

void CommandRun::name() { name_run(outputs_, command_, options_); }

void CommandRun::begin_writing() {
  if (outputs_.run_id().empty()) name();
  phase_ = Clock::now();
}

void CommandRun::end_writing() { write_seconds_ = seconds_since(phase_); }

double CommandRun::elapsed() const { return seconds_since(start_); }

Json CommandRun::timings(const StageTimes& stages) const {
  return timings_json(read_seconds_, validate_seconds_, stages, write_seconds_, elapsed());
}

void CommandRun::commit(const std::string& report_path, const Json& report) {
  if (processes_.rank != 0) return;  // rank 0 writes the run's files
  if (report_path.empty()) {
    outputs_.commit();
    return;
  }
  if (!processes_.distributed) {
    write_report(outputs_, report_path, report);
  } else {
    Json with_processes = report;
    with_processes["processes"] = processes_.size;
    write_report(outputs_, report_path, with_processes);
  }
  outputs_.commit();
}

}  // namespace sqe::cli
