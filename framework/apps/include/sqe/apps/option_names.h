#pragma once
// The pipelines' closed choices as enums, each with ONE name table. The parser, the error
// messages, the program's --help, its run files and reports, and the docs all read these tables,
// so a name cannot be accepted in one place and refused in another. Energies are open instead:
// they are looked up by name in the energy registry (sqe/energy_registry.h).
//
//   const ArapStart s = parse_name<ArapStart>("larap");  // throws InvalidArgument if unknown
//   to_string(s) == "larap";  names<ArapStart>() == {"asap", "larap", "rest"}
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "sqe/energies/tutte.h"
#include "sqe/beta_normalization.h"
#include "sqe/errors.h"

namespace sqe {

/// The regularisation of a planar deformation: the energy's own smoothness (W_n, the paper's),
/// none (beta ignored: A_n), or a Tikhonov baseline (1-beta) E_P + beta E_R^T on u or on the
/// displacement d = u - x, first order (gradient), second order (Laplacian) or identity.
enum class Regularizer { energy_smoothness, none, tikhonov_u1, tikhonov_u2, tikhonov_d1, tikhonov_d2, tikhonov_identity };

/// Start of planar ARAP: the ASAP or LARAP solution of the same beta and handles, or the rest pose.
enum class ArapStart { asap, larap, rest };

/// Start of surface ARAP: the rest pose moved by the rigid motion that best fits the handles, or
/// the rest pose itself.
enum class SurfaceStart { rigid_fit, rest };

/// Parametrisation method: LSCM (linear), ARAP (local/global, started from ParametrizeStart) or
/// SLIM (symmetric Dirichlet from a Tutte start, flip-free line search: never folds).
enum class ParametrizeMethod { lscm, arap, slim };

/// Start of the ARAP parametrisation: LSCM with the same pins and beta, or a harmonic disk map.
enum class ParametrizeStart { lscm, harmonic };

/// How `--beta auto` chose its beta: the smallest flip-free one found, or (no trial flip-free) the
/// trial of least maximum distortion.
enum class BetaOutcome { flip_free, min_distortion };

/// The name table of an enum: `kind` / `kinds` name it in messages ("unknown energy 'x'; known
/// energies: ..."), `entries` pairs every value with its one spelling.
template <typename Enum>
struct NameTable;

template <>
struct NameTable<Regularizer> {
  static constexpr const char* kind = "regularizer";
  static constexpr const char* kinds = "regularizers";
  static constexpr std::array<std::pair<Regularizer, const char*>, 7> entries{{
      {Regularizer::energy_smoothness, "energy-smoothness"}, {Regularizer::none, "none"},
      {Regularizer::tikhonov_u1, "tikhonov-u1"}, {Regularizer::tikhonov_u2, "tikhonov-u2"},
      {Regularizer::tikhonov_d1, "tikhonov-d1"}, {Regularizer::tikhonov_d2, "tikhonov-d2"},
      {Regularizer::tikhonov_identity, "tikhonov-identity"}}};
};

template <>
struct NameTable<ArapStart> {
  static constexpr const char* kind = "ARAP start";
  static constexpr const char* kinds = "ARAP starts";
  static constexpr std::array<std::pair<ArapStart, const char*>, 3> entries{{
      {ArapStart::asap, "asap"}, {ArapStart::larap, "larap"}, {ArapStart::rest, "rest"}}};
};

template <>
struct NameTable<SurfaceStart> {
  static constexpr const char* kind = "surface ARAP start";
  static constexpr const char* kinds = "surface ARAP starts";
  static constexpr std::array<std::pair<SurfaceStart, const char*>, 2> entries{{
      {SurfaceStart::rigid_fit, "rigid-fit"}, {SurfaceStart::rest, "rest"}}};
};

template <>
struct NameTable<ParametrizeMethod> {
  static constexpr const char* kind = "parametrisation method";
  static constexpr const char* kinds = "methods";
  static constexpr std::array<std::pair<ParametrizeMethod, const char*>, 3> entries{{
      {ParametrizeMethod::lscm, "lscm"}, {ParametrizeMethod::arap, "arap"}, {ParametrizeMethod::slim, "slim"}}};
};

template <>
struct NameTable<TutteWeights> {
  static constexpr const char* kind = "Tutte weighting";
  static constexpr const char* kinds = "Tutte weightings";
  static constexpr std::array<std::pair<TutteWeights, const char*>, 2> entries{{
      {TutteWeights::uniform, "uniform"}, {TutteWeights::cotan, "cotan"}}};
};

template <>
struct NameTable<ParametrizeStart> {
  static constexpr const char* kind = "parametrisation ARAP start";
  static constexpr const char* kinds = "starts";
  static constexpr std::array<std::pair<ParametrizeStart, const char*>, 2> entries{{
      {ParametrizeStart::lscm, "lscm"}, {ParametrizeStart::harmonic, "harmonic"}}};
};

template <>
struct NameTable<BetaOutcome> {
  static constexpr const char* kind = "beta search outcome";
  static constexpr const char* kinds = "outcomes";
  static constexpr std::array<std::pair<BetaOutcome, const char*>, 2> entries{{
      {BetaOutcome::flip_free, "flip-free"}, {BetaOutcome::min_distortion, "min-distortion"}}};
};

template <>
struct NameTable<BetaNormalization> {
  static constexpr const char* kind = "beta normalisation";
  static constexpr const char* kinds = "beta normalisations";
  static constexpr std::array<std::pair<BetaNormalization, const char*>, 3> entries{{
      {BetaNormalization::paper, "paper"}, {BetaNormalization::scale, "scale"},
      {BetaNormalization::gradient, "gradient"}}};
};

/// Every name of `Enum`, in table order.
template <typename Enum>
std::vector<std::string> names() {
  std::vector<std::string> out;
  for (const auto& entry : NameTable<Enum>::entries) out.emplace_back(entry.second);
  return out;
}

/// The one spelling of `value`.
template <typename Enum, typename Table = NameTable<Enum>>
std::string to_string(Enum value) {
  for (const auto& entry : Table::entries)
    if (entry.first == value) return entry.second;
  return "?";  // unreachable for a value of the enum
}

/// The value spelled `name`. Throws InvalidArgument "unknown <kind> '<name>'; known <kinds>: a, b".
template <typename Enum>
Enum parse_name(const std::string& name) {
  for (const auto& entry : NameTable<Enum>::entries)
    if (name == entry.second) return entry.first;
  throw InvalidArgument("unknown " + std::string(NameTable<Enum>::kind) + " '" + name + "'; known " +
                        NameTable<Enum>::kinds + ": " + join_names(names<Enum>()));
}

}  // namespace sqe
