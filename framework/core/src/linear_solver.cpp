#include "sqe/linear_solver.h"

#include <cstdlib>
#include <mutex>
#include <sstream>
#include <utility>

#include "sqe/errors.h"

namespace sqe {
namespace {

struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, LinearSolverFactory>> entries;  // registration order
};

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace

void register_linear_solver(const std::string& name, LinearSolverFactory factory) {
  if (name.empty() || name.find_first_of(":,= ") != std::string::npos)
    throw InvalidArgument("solver name '" + name + "' must be non-empty without ':', ',', '=' or spaces");
  if (!factory) throw InvalidArgument("solver '" + name + "': no factory");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& entry : r.entries)
    if (entry.first == name) {
      entry.second = std::move(factory);
      return;
    }
  r.entries.emplace_back(name, std::move(factory));
}

std::vector<std::string> linear_solver_names() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& entry : r.entries) names.push_back(entry.first);
  return names;
}

std::string solver_config_string(const SolverOptions& options) {
  std::ostringstream out;
  out.precision(17);
  out << options.name << ":tolerance=" << options.tolerance << ",max_iterations=" << options.max_iterations
      << ",preconditioner=" << options.preconditioner << ",warm_start=" << (options.warm_start ? "true" : "false")
      << ",singular_pivot_ratio=" << options.singular_pivot_ratio;
  return out.str();
}

bool all_finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

std::unique_ptr<LinearSolver> make_linear_solver(const SolverOptions& options) {
  if (!(options.singular_pivot_ratio >= 0.0 && options.singular_pivot_ratio < 1.0))
    throw InvalidArgument("singular_pivot_ratio must be in [0, 1)");
  LinearSolverFactory factory;
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& entry : r.entries)
      if (entry.first == options.name) factory = entry.second;
  }
  if (!factory) {
    const auto names = linear_solver_names();
    if (names.empty())
      throw InvalidArgument("unknown solver '" + options.name +
                            "': no solver is registered (link sqe::backends and include <sqe/backends.h>)");
    throw InvalidArgument("unknown solver '" + options.name + "'; known solvers: " + join_names(names));
  }
  return factory(options);
}

SolverOptions parse_solver_config(const std::string& config) {
  SolverOptions options;
  const auto colon = config.find(':');
  options.name = config.substr(0, colon);
  if (colon == std::string::npos) return options;
  std::stringstream rest(config.substr(colon + 1));
  std::string item;
  while (std::getline(rest, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InvalidArgument("solver config: expected key=value, got '" + item + "'");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    char* end = nullptr;
    if (key == "tolerance") {
      options.tolerance = std::strtod(value.c_str(), &end);
      if (*end || !(options.tolerance > 0)) throw InvalidArgument("solver config: bad tolerance '" + value + "'");
    } else if (key == "max_iterations") {
      options.max_iterations = static_cast<int>(std::strtol(value.c_str(), &end, 10));
      if (*end || options.max_iterations < 0) throw InvalidArgument("solver config: bad max_iterations '" + value + "'");
    } else if (key == "singular_pivot_ratio") {
      options.singular_pivot_ratio = std::strtod(value.c_str(), &end);
      if (*end) throw InvalidArgument("solver config: bad singular_pivot_ratio '" + value + "'");
    } else if (key == "preconditioner") {
      options.preconditioner = value;
    } else if (key == "warm_start") {
      if (value != "true" && value != "false") throw InvalidArgument("solver config: warm_start must be true or false");
      options.warm_start = value == "true";
    } else {
      throw InvalidArgument("solver config: unknown key '" + key +
                            "' (known: tolerance, max_iterations, preconditioner, warm_start, singular_pivot_ratio)");
    }
  }
  return options;
}

}  // namespace sqe
