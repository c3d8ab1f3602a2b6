#include "report.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "sqe/io/atomic_file.h"
#include "sqe/parallelism.h"

namespace sqe::cli {

Json summary_json(const Summary& s) { return Json{{"min", s.min}, {"mean", s.mean}, {"max", s.max}}; }

void add_solve_keys(Json& report, const SolveSummary& solved, const Mesh& mesh, const std::vector<Index>& flipped,
                    bool all_elements) {
  const size_t listed = all_elements ? flipped.size() : std::min(flipped.size(), kFlippedListed);
  report["E_P"] = solved.result.integral_energy;
  report["E_R"] = solved.result.variation_energy;
  report["E"] = solved.result.energy;
  report["flips"] = flipped.size();
  report["flipped"] = std::vector<Index>(flipped.begin(), flipped.begin() + static_cast<long>(listed));
  if (all_elements) {
    const Eigen::VectorXd& e = solved.result.element_energy;
    report["element_energy"] = std::vector<double>(e.data(), e.data() + e.size());
  }
  report["vertices"] = mesh.vertex_count();
  report["triangles"] = mesh.element_count();
  report["iterations"] = solved.iterations;
  report["converged"] = solved.converged;
  report["energy_history"] = solved.energy_history;
  report["solver"] = solved.solver;
  report["factorizations"] = solved.factorizations;
  if (solved.pivot_ratio) report["pivot_ratio"] = *solved.pivot_ratio;
  report["threads"] = active_thread_count();
}

Json timings_json(double read, double validate, const StageTimes& stages, double write, double total) {
  return Json{{"read", read},       {"validate", validate}, {"assembly", stages.assembly},
              {"factorization", stages.factorization}, {"solve", stages.solve}, {"write", write},
              {"total", total}};
}

void write_report(const std::string& path, const Json& report) {
  write_file_atomically(path, [&](std::ostream& out) { out << report.dump(2) << "\n"; });
}

Eigen::VectorXd flipped_field(const std::vector<Index>& flipped, Index element_count) {
  Eigen::VectorXd field = Eigen::VectorXd::Zero(element_count);
  for (const Index t : flipped) field(t) = 1.0;
  return field;
}

std::string iteration_note(const SolveSummary& solved, const LocalGlobalOptions& iteration, bool iterative) {
  if (!iterative) return "";
  std::string note = fmt::format(" iterations={}", solved.iterations);
  if (!solved.converged)
    note += fmt::format(" (stopped at the cap of {} steps before the tolerance {})", iteration.max_iterations,
                        iteration.tolerance);
  return note;
}

void log_solve(const std::string& what, const SolveSummary& solved) {
  for (size_t k = 0; k < solved.energy_history.size() && solved.energy_history.size() > 1; ++k)
    spdlog::debug("{}: step {}: objective {:.12g}", what, k, solved.energy_history[k]);
  spdlog::debug("{}: solver {}, {} factorization(s); assembly {:.3f} s, factorization {:.3f} s, solve {:.3f} s", what,
                solved.solver, solved.factorizations, solved.times.assembly, solved.times.factorization,
                solved.times.solve);
}

}  // namespace sqe::cli
