#pragma once
// `--reference ceres` of `sqe deform`: the Ceres optimum of the energy the local/global run
// minimises, and the relative gap of every step's objective to it (how many steps are enough).
#include <vector>

#include <nlohmann/json.hpp>

#include "sqe/beta_normalization.h"
#include "sqe/energy_registry.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"
#include "sqe/mesh.h"

namespace sqe::cli {

/// The report's "reference" object for the local/global run `solved` of `energy`: {"method":
/// "ceres", "objective", "energy", "iterations", "converged", "seconds", "gap": [(E_k - E*) / E*
/// for every entry of solved.energy_history], "from_result": {the same for Ceres started from the
/// run's result}}. Ceres starts from the run's own start (solved.start; a linear energy's solution
/// for runs without one), so that the gap compares
/// two methods from one initial guess; "from_result" tells the gap to the optimum of the run's
/// basin. The objective is the one the run minimises: the energy in its residual form
/// (EnergyDescription::reference; ARAP with its rotations eliminated, ||F - R(F)||^2_{W_n}) for
/// the independent local step, "joint" J(u, R) with the rotations as unknowns
/// (sqe/references/joint_rotation_reference.h) for the coupled one. Hard handles held, soft ones
/// (none: an empty set) pulled with `soft_weight`. Throws InvalidArgument when `energy` has no
/// reference of that objective.
nlohmann::ordered_json reference_gap(const EnergyDescription& energy, const EnergyParameters& parameters,
                                     const Mesh& mesh, const HandleSet& hard, const HandleSet& soft, double soft_weight,
                                     double beta, BetaNormalization normalization, const SolveSummary& solved);

}  // namespace sqe::cli
