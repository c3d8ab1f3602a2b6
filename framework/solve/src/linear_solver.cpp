#include "sqe/linear_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <sstream>
#include <utility>

#include "config_words.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

using detail::round_trip;
using detail::usable_in_config;

struct Entry {
  std::string name;
  LinearSolverFactory factory;
  std::vector<std::string> option_keys;
  std::function<SolverProcesses()> processes;  // empty: one process
};

struct Registry {
  std::mutex mutex;
  std::vector<Entry> entries;  // registration order
};

Registry& registry() {
  static Registry instance;
  return instance;
}

/// The entry of `name` copied out under the lock; nullopt for an unknown name.
std::optional<Entry> find_entry(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& entry : r.entries)
    if (entry.name == name) return entry;
  return std::nullopt;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string shape(const Eigen::SparseMatrix<double>& m) {
  return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
}

bool all_values_finite(const Eigen::SparseMatrix<double>& m) {
  // Uncompressed matrices have gaps in valuePtr(): walk the stored entries.
  for (Eigen::Index col = 0; col < m.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, col); it; ++it)
      if (!std::isfinite(it.value())) return false;
  return true;
}

}  // namespace

// --- LinearSolver: checks and counts, then the backend ---

SolverStatus LinearSolver::analyze(const Eigen::SparseMatrix<double>& matrix) {
  if (matrix.rows() != matrix.cols())
    throw InvalidArgument(name() + ": analyze needs a square matrix, got " + shape(matrix));
  analyzed_ = factored_ = false;
  size_ = matrix.rows();
  ++analyses_;
  SolverStatus status = do_analyze(matrix);
  analyzed_ = status.success;
  return status;
}

bool LinearSolver::sum_over_processes() {
  if (!sums_over_processes_) sums_over_processes_ = do_sum_over_processes();
  return sums_over_processes_;
}

SolverStatus LinearSolver::factorize(const Eigen::SparseMatrix<double>& matrix) {
  factored_ = false;
  if (!analyzed_) return SolverStatus::failure(name() + ": factorize called before a successful analyze");
  if (matrix.rows() != size_ || matrix.cols() != size_)
    throw InvalidArgument(name() + ": factorize got a " + shape(matrix) + " matrix, analyze a " +
                          std::to_string(size_) + " x " + std::to_string(size_) + " one");
  if (!all_values_finite(matrix)) return SolverStatus::failure(name() + ": matrix has NaN or Inf entries");
  ++factorizations_;
  SolverStatus status = do_factorize(matrix);
  factored_ = status.success;
  return status;
}

SolverStatus LinearSolver::solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const {
  if (!factored_) return SolverStatus::failure(name() + ": no valid factorisation");
  if (rhs.rows() != size_)
    throw InvalidArgument(name() + ": right-hand side has " + std::to_string(rhs.rows()) + " rows, the matrix " +
                          std::to_string(size_));
  if (!all_finite(rhs)) return SolverStatus::failure(name() + ": right-hand side has NaN or Inf entries");
  SolverStatus status = do_solve(rhs, solution);
  if (status.success && (solution.rows() != rhs.rows() || solution.cols() != rhs.cols()))
    return SolverStatus::failure(name() + ": backend returned a solution of the wrong shape");
  if (status.success && !all_finite(solution))
    return SolverStatus::failure(name() + ": solution has NaN or Inf entries");
  return status;
}

void LinearSolver::prepare_repeated_solves() const {
  if (factored_) do_prepare_repeated_solves();
}

// --- Options ---

std::string SolverOptions::validate() const {
  std::ostringstream why;
  if (name.empty()) return "name must not be empty";
  if (!(direct.singular_pivot_ratio >= 0.0 && direct.singular_pivot_ratio < 1.0)) {
    why << "direct.singular_pivot_ratio must be in [0, 1), got " << direct.singular_pivot_ratio;
    return why.str();
  }
  if (!(iterative.tolerance > 0.0 && iterative.tolerance < 1.0)) {
    why << "iterative.tolerance must be in (0, 1), got " << iterative.tolerance;
    return why.str();
  }
  if (iterative.max_iterations < 1) {
    why << "iterative.max_iterations must be >= 1, got " << iterative.max_iterations;
    return why.str();
  }
  if (iterative.preconditioner != "ichol" && iterative.preconditioner != "jacobi")
    return "iterative.preconditioner must be ichol or jacobi, got '" + iterative.preconditioner + "'";
  for (const auto& [key, value] : backend) {
    if (!usable_in_config(key))
      return "backend option key '" + key + "' must be non-empty without ':', ',', '=' or spaces";
    if (contains(builtin_solver_option_keys(), key)) return "backend option '" + key + "' is a built-in key";
    if (value.find(',') != std::string::npos) return "backend option " + key + ": value '" + value + "' has a ','";
  }
  return "";
}

bool SolverOptions::is_valid(std::string* error) const {
  std::string why = validate();
  if (error) *error = why;
  return why.empty();
}

double singular_pivot_threshold(const DirectOptions& options, Eigen::Index n) {
  if (options.singular_pivot_ratio == 0.0) return 0.0;
  // Round-off pivots of singular problems grow like a small multiple of n eps; 10 n eps stays
  // well above them and well below the ratios of well-posed, ill-conditioned problems
  // (tests/test_backend_conformance.cpp).
  const double round_off = 10.0 * static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  return std::max(options.singular_pivot_ratio, round_off);
}

// --- Registry ---

std::vector<std::string> builtin_solver_option_keys() {
  return {"tolerance", "max_iterations", "preconditioner", "warm_start", "singular_pivot_ratio"};
}

void register_linear_solver(const std::string& name, LinearSolverFactory factory,
                            std::vector<std::string> option_keys) {
  if (!usable_in_config(name))
    throw InvalidArgument("solver name '" + name + "' must be non-empty without ':', ',', '=' or spaces");
  if (!factory) throw InvalidArgument("solver '" + name + "': no factory");
  for (const auto& key : option_keys) {
    if (!usable_in_config(key))
      throw InvalidArgument("solver '" + name + "': option key '" + key +
                            "' must be non-empty without ':', ',', '=' or spaces");
    if (contains(builtin_solver_option_keys(), key))
      throw InvalidArgument("solver '" + name + "': option key '" + key + "' is a built-in key");
  }
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& entry : r.entries)
    if (entry.name == name) {
      entry.factory = std::move(factory);
      entry.option_keys = std::move(option_keys);
      entry.processes = nullptr;  // a replaced solver declares its own
      return;
    }
  r.entries.push_back({name, std::move(factory), std::move(option_keys), nullptr});
}

void set_linear_solver_processes(const std::string& name, std::function<SolverProcesses()> processes) {
  if (!processes) throw InvalidArgument("solver '" + name + "': no processes function");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& entry : r.entries)
    if (entry.name == name) {
      entry.processes = std::move(processes);
      return;
    }
  throw InvalidArgument("solver '" + name + "' is not registered");
}

SolverProcesses linear_solver_processes(const std::string& name) {
  const auto entry = find_entry(name);
  if (!entry || !entry->processes) return {};
  SolverProcesses processes = entry->processes();
  processes.distributed = true;
  return processes;
}

bool unregister_linear_solver(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto found = std::find_if(r.entries.begin(), r.entries.end(), [&](const Entry& e) { return e.name == name; });
  if (found == r.entries.end()) return false;
  r.entries.erase(found);
  return true;
}

std::vector<std::string> linear_solver_names() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& entry : r.entries) names.push_back(entry.name);
  return names;
}

std::vector<std::string> linear_solver_option_keys(const std::string& name) {
  const auto entry = find_entry(name);
  return entry ? entry->option_keys : std::vector<std::string>{};
}

namespace {

/// The registry entry of options.name after the checks of check_linear_solver.
Entry checked_entry(const SolverOptions& options) {
  const std::string invalid = options.validate();
  if (!invalid.empty()) throw InvalidArgument("solver options: " + invalid);
  const auto entry = find_entry(options.name);
  if (!entry) {
    const auto names = linear_solver_names();
    if (names.empty())
      throw InvalidArgument("unknown solver '" + options.name +
                            "': no solver is registered (link sqe::backends and include <sqe/backends.h>)");
    throw InvalidArgument("unknown solver '" + options.name + "'; known solvers: " + join_names(names));
  }
  for (const auto& item : options.backend)
    if (!contains(entry->option_keys, item.first))
      throw InvalidArgument("solver '" + options.name + "' has no option '" + item.first + "'");
  return *entry;
}

}  // namespace

void check_linear_solver(const SolverOptions& options) { checked_entry(options); }

SolverOptions parse_registered_solver_config(const std::string& config) {
  SolverOptions options = parse_solver_config(config);
  check_linear_solver(options);
  return options;
}

std::unique_ptr<LinearSolver> make_linear_solver(const SolverOptions& options) {
  const Entry entry = checked_entry(options);
  auto solver = entry.factory(options);
  if (!solver) throw InvalidArgument("solver '" + options.name + "': the factory returned no solver");
  return solver;
}

// --- Config strings ---

std::string solver_config_string(const SolverOptions& options) {
  std::ostringstream out;
  out << options.name << ":tolerance=" << round_trip(options.iterative.tolerance)
      << ",max_iterations=" << options.iterative.max_iterations
      << ",preconditioner=" << options.iterative.preconditioner
      << ",warm_start=" << (options.iterative.warm_start ? "true" : "false")
      << ",singular_pivot_ratio=" << round_trip(options.direct.singular_pivot_ratio);
  for (const auto& [key, value] : options.backend) out << ',' << key << '=' << value;
  return out.str();
}

bool all_finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

SolverOptions parse_solver_config(const std::string& config) {
  SolverOptions options;
  const auto colon = config.find(':');
  options.name = config.substr(0, colon);
  if (colon != std::string::npos) {
    const std::vector<std::string> declared = linear_solver_option_keys(options.name);
    std::stringstream rest(config.substr(colon + 1));
    std::string item;
    while (std::getline(rest, item, ',')) {
      const auto eq = item.find('=');
      if (eq == std::string::npos) throw InvalidArgument("solver config: expected key=value, got '" + item + "'");
      const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
      auto bad = [&](const std::string& what) {
        return InvalidArgument("solver config: bad " + key + " '" + value + "'" +
                               (what.empty() ? "" : " (" + what + ")"));
      };
      char* end = nullptr;
      if (key == "tolerance") {
        options.iterative.tolerance = std::strtod(value.c_str(), &end);
        if (value.empty() || *end) throw bad("a number");
      } else if (key == "max_iterations") {
        const long n = std::strtol(value.c_str(), &end, 10);
        if (value.empty() || *end || n < 1 || n > 1000000000) throw bad("an integer >= 1");
        options.iterative.max_iterations = static_cast<int>(n);
      } else if (key == "singular_pivot_ratio") {
        options.direct.singular_pivot_ratio = std::strtod(value.c_str(), &end);
        if (value.empty() || *end) throw bad("a number");
      } else if (key == "preconditioner") {
        options.iterative.preconditioner = value;
      } else if (key == "warm_start") {
        if (value != "true" && value != "false")
          throw InvalidArgument("solver config: warm_start must be true or false");
        options.iterative.warm_start = value == "true";
      } else if (contains(declared, key)) {
        options.backend[key] = value;
      } else {
        std::vector<std::string> known = builtin_solver_option_keys();
        known.insert(known.end(), declared.begin(), declared.end());
        throw InvalidArgument("solver config: unknown key '" + key + "' (known: " + join_names(known) + ")");
      }
    }
  }
  const std::string invalid = options.validate();
  if (!invalid.empty()) throw InvalidArgument("solver config '" + config + "': " + invalid);
  return options;
}

}  // namespace sqe
