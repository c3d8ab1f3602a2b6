#pragma once
// `--reference ceres` of `sqe deform`: the Ceres optimum of the same smoothed ARAP energy, and the
// relative gap of every local/global step's objective to it (how many steps are enough).
#include <vector>

#include <nlohmann/json.hpp>

#include "sqe/beta_normalization.h"
#include "sqe/handles.h"
#include "sqe/mesh.h"

namespace sqe::cli {

/// The report's "reference" object: {"method": "ceres", "energy", "iterations", "converged",
/// "seconds", "gap": [(E_k - E*) / E* for every entry of `history`]}. Ceres starts from `start`
/// (the local/global result, so that it finds the optimum of the same basin). planar: |V| x 2
/// positions and hard handles; surface: |V| x 3 with hard and soft handles.
nlohmann::ordered_json planar_arap_reference(const Mesh& planar, const HandleSet& handles, double beta, BetaNormalization normalization,
                                             const std::vector<double>& history, const Eigen::MatrixXd& start);
nlohmann::ordered_json surface_arap_reference(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                                              double soft_weight, double beta, BetaNormalization normalization,
                                              const std::vector<double>& history, const Eigen::MatrixXd& start);

}  // namespace sqe::cli
