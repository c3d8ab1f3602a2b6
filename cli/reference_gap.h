#pragma once
// `--reference ceres` of `sqe deform`: the Ceres optimum of the energy the local/global run
// minimises, and the relative gap of every step's objective to it (how many steps are enough).
#include <vector>

#include <nlohmann/json.hpp>

#include "sqe/beta_normalization.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"
#include "sqe/mesh.h"

namespace sqe::cli {

/// The report's "reference" object for the local/global run `solved`: {"method": "ceres",
/// "objective", "energy", "iterations", "converged", "seconds", "gap": [(E_k - E*) / E* for every
/// entry of solved.energy_history], "from_result": {the same for Ceres started from the run's
/// result}}. Ceres starts from the run's own start (solved.start), so that the gap compares two
/// methods from one initial guess; "from_result" tells the gap to the optimum of the run's basin.
/// The objective is the one the run minimises: ||F - R(F)||^2_{W_n} ("rotations eliminated") for
/// the independent local step, J(u, R) with the rotations as unknowns ("joint") for the coupled
/// one. planar: |V| x 2 positions and hard handles; surface: |V| x 3 with hard and soft handles.
nlohmann::ordered_json planar_arap_reference(const Mesh& planar, const HandleSet& handles, double beta,
                                             BetaNormalization normalization, const SolveSummary& solved);
nlohmann::ordered_json surface_arap_reference(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                                              double soft_weight, double beta, BetaNormalization normalization,
                                              const SolveSummary& solved);

}  // namespace sqe::cli
