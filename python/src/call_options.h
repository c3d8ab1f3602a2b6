#pragma once
// The options every pipeline call of the module takes (deform, parametrize, Problem), checked
// with the program's messages: threads, the stopping rule and local step, W_n's beta, the energy
// by name, and handle vertices with their targets.
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <variant>

#include "sqe/apps/beta_search.h"
#include "sqe/energy_registry.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"
#include "sqe/smoothing_norm.h"

namespace sqe::python {

namespace py = pybind11;

/// `threads` when >= 0 (0: all cores); throws InvalidArgument otherwise.
int checked_threads(int threads);

/// The program's stopping rule: `iterations` steps exactly, or until `tolerance` (at most
/// `max_iterations` steps).
LocalGlobalOptions stopping_rule(const std::optional<int>& iterations, double tolerance, int max_iterations);

/// `iteration` with the program's local step: a LocalStep name and sweeps in [1, 100].
LocalGlobalOptions with_local_step(LocalGlobalOptions iteration, const std::string& local_step, int sweeps);

/// W_n's options of a call: beta, the normalisation of B by name (BetaNormalization: paper,
/// scale, gradient; empty: paper, or scale with `scale_invariant`) and the scale-invariant flag
/// (an alias of "scale"). Throws InvalidArgument for an unknown name or a name other than scale
/// with scale_invariant.
SmoothingNormOptions norm_of(double beta, bool scale_invariant, const std::string& beta_normalization = "");

/// beta of a call: a number (W_n's beta, checked with the norm) or "auto", the smallest flip-free
/// beta (sqe/apps/beta_search.h).
struct BetaChoice {
  double value = 0;  // 0 for "auto": the search's first trial
  bool automatic = false;
};
/// Throws InvalidArgument for a string other than "auto".
BetaChoice beta_choice(const std::variant<double, std::string>& beta);

/// The search of beta="auto" (its beta_max and tolerance; None: the program's defaults 0.9, 0.01),
/// or nothing without "auto", where giving either is an error (as `sqe deform` refuses
/// --beta-max without --beta auto). Throws InvalidArgument.
std::optional<BetaSearchOptions> beta_search_of(const BetaChoice& beta, const std::optional<double>& beta_max,
                                                const std::optional<double>& beta_tolerance);

/// The registered energy `text` ("NAME[:key=value,...]"; empty: the kind's default) for a mesh
/// of `kind`, its options resolved into `parameters`.
EnergyDescription chosen_energy(const std::string& text, MeshKind kind, EnergyParameters& parameters);

/// Vertices (H,) named `names` in [0, vertex_count) and their targets (H, dimension) named
/// `positions`. Throws InvalidArgument naming the array and the shape expected.
HandleSet handle_set(const py::handle& vertices, const py::handle& targets, const std::string& names,
                     const std::string& positions, Index vertex_count, int dimension);

}  // namespace sqe::python
