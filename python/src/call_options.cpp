#include "call_options.h"

#include "array_checks.h"
#include "sqe/apps/option_names.h"
#include "sqe/errors.h"

namespace sqe::python {

int checked_threads(int threads) {
  if (threads < 0) throw InvalidArgument("threads must be >= 0 (0: all cores), got " + std::to_string(threads));
  return threads;
}

LocalGlobalOptions stopping_rule(const std::optional<int>& iterations, double tolerance, int max_iterations) {
  LocalGlobalOptions o;
  if (iterations && *iterations < 0) throw InvalidArgument("iterations must be >= 0 (None: until the tolerance)");
  if (!(tolerance > 0 && tolerance < 1)) throw InvalidArgument("tolerance must be in (0, 1), got " + std::to_string(tolerance));
  if (max_iterations < 1) throw InvalidArgument("max_iterations must be >= 1, got " + std::to_string(max_iterations));
  o.iterations = iterations ? *iterations : -1;
  o.tolerance = tolerance;
  o.max_iterations = max_iterations;
  return o;
}

LocalGlobalOptions with_local_step(LocalGlobalOptions iteration, const std::string& local_step, int sweeps) {
  iteration.local_step = parse_local_step(local_step);
  if (sweeps < 1 || sweeps > 100) throw InvalidArgument("sweeps must be in [1, 100], got " + std::to_string(sweeps));
  iteration.sweeps = sweeps;
  return iteration;
}

SmoothingNormOptions norm_of(double beta, bool scale_invariant, const std::string& beta_normalization) {
  SmoothingNormOptions norm;
  norm.beta = beta;
  if (beta_normalization.empty()) {
    norm.normalization = scale_invariant ? BetaNormalization::scale : BetaNormalization::paper;
    return norm;
  }
  norm.normalization = parse_name<BetaNormalization>(beta_normalization);
  if (scale_invariant && norm.normalization != BetaNormalization::scale)
    throw InvalidArgument("scale_invariant=True means beta_normalization=\"scale\"; it cannot be combined with "
                          "beta_normalization=\"" + beta_normalization + "\"");
  return norm;
}

BetaChoice beta_choice(const std::variant<double, std::string>& beta) {
  if (const double* value = std::get_if<double>(&beta)) return BetaChoice{*value, false};
  const std::string& word = std::get<std::string>(beta);
  if (word != "auto") throw InvalidArgument("beta must be a number in [0, 1) or \"auto\", got \"" + word + "\"");
  return BetaChoice{0.0, true};
}

std::optional<BetaSearchOptions> beta_search_of(const BetaChoice& beta, const std::optional<double>& beta_max,
                                                const std::optional<double>& beta_tolerance) {
  if (!beta.automatic) {
    if (beta_max || beta_tolerance) throw InvalidArgument("beta_max and beta_tolerance apply only with beta=\"auto\"");
    return std::nullopt;
  }
  BetaSearchOptions search;
  if (beta_max) search.beta_max = *beta_max;
  if (beta_tolerance) search.tolerance = *beta_tolerance;
  check_beta_search(search);
  return search;
}

EnergyDescription chosen_energy(const std::string& text, MeshKind kind, EnergyParameters& parameters) {
  const EnergyChoice choice = parse_energy_choice(text.empty() ? default_energy(kind) : text);
  EnergyDescription description = find_energy(choice.name, kind);
  parameters = resolve_energy_parameters(description, choice.given);
  return description;
}

HandleSet handle_set(const py::handle& vertices, const py::handle& targets, const std::string& names,
                     const std::string& positions, Index vertex_count, int dimension) {
  HandleSet h;
  h.vertices = index_vector(vertices, names, "(H,)", -1, vertex_count);
  const std::string d = std::to_string(dimension);
  h.positions = real_matrix(targets, positions, "(H, " + d + ") with H = len(" + names + ") = " +
                                                    std::to_string(h.vertices.size()),
                            static_cast<Eigen::Index>(h.vertices.size()), {dimension});
  return h;
}

}  // namespace sqe::python
