#include "reference_gap.h"

#include "sqe/assembly.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/references/joint_rotation_reference.h"
#include "sqe/smoothing_norm.h"
#include "sqe/sparse_products.h"

namespace sqe::cli {
namespace {

using Json = nlohmann::ordered_json;

Json run_json(double energy, int iterations, bool converged, double seconds, const std::vector<double>& history) {
  Json gap = Json::array();
  for (double e : history) gap.push_back((e - energy) / energy);
  return {{"energy", energy}, {"iterations", iterations}, {"converged", converged}, {"seconds", seconds}, {"gap", gap}};
}

}  // namespace

Json reference_gap(const EnergyDescription& energy, const EnergyParameters& parameters, const Mesh& mesh,
                   const HandleSet& hard, const HandleSet& soft, double soft_weight, double beta,
                   BetaNormalization normalization, const SolveSummary& solved) {
  SmoothingNormOptions options;
  options.beta = beta;
  options.normalization = normalization;
  const SmoothingNorm norm(mesh, options);
  const VertexConstraints constraints = VertexConstraints::of(hard, soft, soft_weight);
  const Eigen::MatrixXd soft_positions = soft.vertices.empty() ? Eigen::MatrixXd() : soft.positions;
  const bool joint = solved.local_step && *solved.local_step == LocalStep::coupled;
  // A linear energy's run has no start of its own: its solution is where Ceres starts.
  const Eigen::MatrixXd& start = solved.start.size() > 0 ? solved.start : solved.result.positions;
  Json out = {{"method", "ceres"}, {"objective", joint ? "joint" : "residual form"}};
  if (joint) {
    // Both starts' targets: each element fitted to its own F (where the coupled run starts), and
    // the run's own at its result, c = F - r.
    const std::unique_ptr<Energy> made = make_energy(energy, mesh, parameters);
    const Eigen::MatrixXd result_targets =
        times(assemble_operator(*made), unknowns_from_positions(*made, solved.result.positions)) - solved.result.residual;
    auto solve = [&](const Eigen::MatrixXd& start, const Eigen::MatrixXd& targets) {
      const ReferenceResult r = minimize_joint_rotations_with_ceres(*made, norm, constraints, hard.positions,
                                                                    soft_positions, start, targets)
                                    .result;
      return run_json(r.energy, r.iterations, r.converged, r.seconds, solved.energy_history);
    };
    out.update(solve(start, assemble_target(*made, start)));
    out["from_result"] = solve(solved.result.positions, result_targets);
    return out;
  }
  if (!energy.reference) throw InvalidArgument("energy '" + energy.name + "' has no reference");
  auto solve = [&](const Eigen::MatrixXd& start) {
    const ReferenceSolution r = energy.reference(mesh, parameters, norm, constraints, hard.positions, soft_positions, start);
    return run_json(r.energy, r.iterations, r.converged, r.seconds, solved.energy_history);
  };
  out.update(solve(start));
  out["from_result"] = solve(solved.result.positions);
  return out;
}

}  // namespace sqe::cli
