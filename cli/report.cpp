#include "report.h"

#include "figure_options.h"

#include "progress.h"
#include "usage_error.h"
#include "version.h"

#include <cmath>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "sqe/errors.h"
#include "sqe/io/atomic_file.h"
#include "sqe/io/mesh_io.h"
#include "sqe/parallelism.h"
#include "sqe/render/render.h"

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
  put_local_step_fields(report, solved);
  report["solver"] = solved.solver;
  report["factorizations"] = solved.factorizations;
  if (solved.pivot_ratio) report["pivot_ratio"] = *solved.pivot_ratio;
  if (solved.factor_entries) report["factor_entries"] = *solved.factor_entries;
  report["threads"] = active_thread_count();
}

namespace {

/// What a beta search, or one of its trials, cost: analyses, factorizations, seconds.
void add_cost_keys(Json& object, int analyses, int factorizations, double seconds) {
  object["analyses"] = analyses;
  object["factorizations"] = factorizations;
  object["seconds"] = seconds;
}

}  // namespace

Json beta_search_json(const BetaSearchResult& search, const BetaSearchOptions& options) {
  Json trials = Json::array();
  for (const BetaTrial& t : search.trials) {
    Json trial{{"beta", t.beta},
               {"flips", t.flips},
               {"max_distortion", t.max_distortion},
               {"iterations", t.iterations},
               {"converged", t.converged}};
    add_cost_keys(trial, t.analyses, t.factorizations, t.seconds);
    trials.push_back(trial);
  }
  Json out{{"outcome", to_string(search.outcome)}, {"beta", search.beta}, {"distortion_metric", search.distortion_metric}};
  add_cost_keys(out, search.analyses, search.factorizations, search.seconds);
  out["beta_max"] = options.beta_max;
  out["tolerance"] = options.tolerance;
  out["trials"] = trials;
  return out;
}

std::string beta_search_note(const BetaSearchResult& search) {
  return fmt::format(" (beta auto: {}, {} trials, {} analyses, {} factorizations)", to_string(search.outcome),
                     search.trials.size(), search.analyses, search.factorizations);
}

BetaSearchOptions beta_search_options(double beta_max, double tolerance) {
  BetaSearchOptions options;
  options.beta_max = beta_max;
  options.tolerance = tolerance;
  check_beta_search(options);
  return options;
}

Json timings_json(double read, double validate, const StageTimes& stages, double write, double total) {
  return Json{{"read", read},       {"validate", validate}, {"assembly", stages.assembly},
              {"factorization", stages.factorization}, {"solve", stages.solve}, {"write", write},
              {"total", total}};
}

namespace {

/// `report` with the program's version as its first key.
Json versioned(const Json& report) {
  Json full = Json::object();
  full["version"] = version();
  for (const auto& [key, value] : report.items()) full[key] = value;
  return full;
}

}  // namespace

void write_report(const std::string& path, const Json& report) {
  write_file_atomically(path, [&](std::ostream& out) { out << versioned(report).dump(2) << "\n"; });
}

std::string name_run(OutputFiles& files, const std::string& command, const RunOptions& options) {
  Json config = options.config();
  for (const char* key : {"out", "png", "report", "out-dir", "threads", "verbose", "quiet", "config"}) config.erase(key);
  for (const char* key : kFigureOptionKeys) config.erase(key);
  return files.name_run(command + " " + config.dump());
}

void write_report(OutputFiles& files, const std::string& path, const Json& report) {
  Json full = versioned(report);
  if (!files.run_id().empty()) full["run"] = files.run_id();
  Json outputs = Json::array();
  for (const OutputFiles::Written& w : files.written())
    if (w.path != path)
      outputs.push_back(Json{{"path", w.path}, {"role", w.role}, {"sha256", w.sha256}, {"bytes", w.bytes}});
  full["outputs"] = outputs;
  files.write(path, [&](std::ostream& out) { out << full.dump(2) << "\n"; });
}

void claim_outputs(OutputFiles& files, const std::vector<std::pair<std::string, std::string>>& inputs,
                   const std::string& out, const std::string& png, const std::string& report) {
  for (const auto& [path, role] : inputs) files.add_input(path, role);
  if (!out.empty()) {
    check_mesh_output_format(out);
    files.add_output(out, "--out");
  }
  if (!png.empty()) {
    check_image_format(png);
    files.add_output(png, "--png");
  }
  if (!report.empty()) files.add_output(report, "--report");
}

int checked_thread_count(int requested) {
  if (requested < 0) throw UsageError("--threads must be >= 0");
  const int hardware = hardware_thread_count();
  if (requested <= hardware) return requested;
  spdlog::info("note: --threads {} is more than the {} hardware threads; using {}", requested, hardware, hardware);
  return hardware;
}

std::string result_warning(size_t flips, Index elements, bool finite_distortion, bool converged) {
  std::vector<std::string> problems;
  if (flips > 0) problems.push_back(fmt::format("{} of {} elements flipped", flips, elements));
  if (!finite_distortion) problems.push_back("distortion is infinite or NaN (degenerate elements)");
  if (!converged) problems.push_back("did not converge");
  if (problems.empty()) return "";
  std::string text = " WARNING: ";
  for (size_t i = 0; i < problems.size(); ++i) text += (i ? "; " : "") + problems[i];
  return text;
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
  if (solved.best_step != solved.iterations) note += fmt::format(" returned step {} (the lowest objective)", solved.best_step);
  if (solved.longest_increase_run >= 3)
    note += fmt::format(" (objective rose in {} steps in a row)", solved.longest_increase_run);
  return note;
}

void log_solve(const std::string& what, const SolveSummary& solved) {
  end_terminal_progress();
  // The steps evaluated (LocalGlobalResult::energy_history_steps), or every one.
  const std::vector<int>& steps = solved.energy_history_steps;
  for (size_t k = 0; k < solved.energy_history.size() && solved.energy_history.size() > 1; ++k)
    spdlog::debug("{}: step {}: objective {:.12g}", what, k < steps.size() ? static_cast<size_t>(steps[k]) : k,
                  solved.energy_history[k]);
  spdlog::debug("{}: solver {}, {} factorization(s); assembly {:.3f} s, factorization {:.3f} s, solve {:.3f} s", what,
                solved.solver, solved.factorizations, solved.times.assembly, solved.times.factorization,
                solved.times.solve);
}

}  // namespace sqe::cli
