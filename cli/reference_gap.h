#pragma once
// `--reference ceres` of `sqe deform`: the Ceres optimum of the same smoothed energy in its
// residual form (EnergyDescription::reference), and the relative gap of every local/global step's
// objective to it (how many steps are enough).
#include <vector>

#include <nlohmann/json.hpp>

#include "sqe/beta_normalization.h"
#include "sqe/energy_registry.h"
#include "sqe/handles.h"
#include "sqe/mesh.h"

namespace sqe::cli {

/// The report's "reference" object: {"method": "ceres", "energy", "iterations", "converged",
/// "seconds", "gap": [(E_k - E*) / E* for every entry of `history`]}. Ceres starts from `start`
/// (|V| x d: the local/global result, so that it finds the optimum of the same basin) with the
/// hard handles held and the soft ones (none: an empty set) pulled with `soft_weight`. Throws
/// InvalidArgument when `energy` has no reference.
nlohmann::ordered_json reference_gap(const EnergyDescription& energy, const EnergyParameters& parameters,
                                     const Mesh& mesh, const HandleSet& hard, const HandleSet& soft, double soft_weight,
                                     double beta, BetaNormalization normalization, const std::vector<double>& history,
                                     const Eigen::MatrixXd& start);

}  // namespace sqe::cli
