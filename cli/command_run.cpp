#include "command_run.h"

#include "beta_normalization_option.h"
#include "input_mesh.h"
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <vector>

#include "sqe/energy_minimizer.h"
#include "sqe/element_partitioner.h"
#include "sqe/mesh_part.h"

namespace sqe::cli {
namespace {
int summary_rank = 0;  // the rank of this process in the latest run's solver

/// This process's peak resident set size in MB (Linux: ru_maxrss in KB).
double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

/// The report's "partition": every rank's figures, gathered by a sum of per-rank slots.
Json partition_json(const MeshPart& part, const std::string& method) {
  constexpr int fields = 6;
  std::vector<double> slots(static_cast<size_t>(fields) * part.size, 0.0);
  double* mine = slots.data() + static_cast<size_t>(fields) * part.rank;
  mine[0] = static_cast<double>(part.owned);
  mine[1] = static_cast<double>(part.ghosts);
  mine[2] = static_cast<double>(part.figures->partial_nonzeros);
  mine[3] = part.figures->assembly_seconds;
  mine[4] = part.figures->setup_seconds;
  mine[5] = peak_rss_mb();
  part.sum_in_place(slots);
  Json ranks = Json::array();
  for (int r = 0; r < part.size; ++r) {
    const double* f = slots.data() + static_cast<size_t>(fields) * r;
    ranks.push_back(Json{{"rank", r},
                         {"elements_owned", static_cast<long long>(f[0])},
                         {"ghost_elements", static_cast<long long>(f[1])},
                         {"partial_nonzeros", static_cast<long long>(f[2])},
                         {"assembly_seconds", f[3]},
                         {"setup_seconds", f[4]},
                         {"peak_rss_mb", f[5]}});
  }
  return Json{{"method", method}, {"ranks", ranks}};
}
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
  solver_name_ = solver.name;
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

std::shared_ptr<const MeshPart> CommandRun::mesh_part(const Mesh& mesh) {
  if (!processes_.distributed || processes_.size < 2) return nullptr;
  if (!part_) {
    const ElementPartitioner partitioner = element_partitioner(solver_name_);
    if (partitioner.partition && mesh.element_count() >= processes_.size) {
      part_ = std::make_shared<MeshPart>(mesh_part_of_owners(mesh, processes_.rank, processes_.size,
                                                             partitioner.partition(element_dual_graph(mesh), processes_.size),
                                                             processes_.sum));
      partitioner_ = partitioner.name;
    } else {
      part_ = std::make_shared<MeshPart>(contiguous_mesh_part(mesh, processes_.rank, processes_.size, processes_.sum));
      partitioner_ = "contiguous";
    }
  }
  return part_;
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
  const Json partition = part_ ? partition_json(*part_, partitioner_) : Json();  // on every rank: collective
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
    if (part_) with_processes["partition"] = partition;
    write_report(outputs_, report_path, with_processes);
  }
  outputs_.commit();
}

}  // namespace sqe::cli
