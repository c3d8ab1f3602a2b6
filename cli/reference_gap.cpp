#include "reference_gap.h"

#include "sqe/assembly.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/smoothing_norm.h"
#include "sqe/sparse_products.h"
#include "sqe/references/ceres_minimizer.h"
#include "sqe/references/joint_rotation_reference.h"
#include "sqe/references/planar_arap_reference.h"
#include "sqe/references/surface_arap_reference.h"

namespace sqe::cli {
namespace {

using Json = nlohmann::ordered_json;

Json run_json(const ReferenceResult& reference, const std::vector<double>& history) {
  Json gap = Json::array();
  for (double energy : history) gap.push_back((energy - reference.energy) / reference.energy);
  return {{"energy", reference.energy},   {"iterations", reference.iterations}, {"converged", reference.converged},
          {"seconds", reference.seconds}, {"gap", gap}};
}

SmoothingNorm norm_of(const Mesh& mesh, double beta, BetaNormalization normalization) {
  SmoothingNormOptions options;
  options.beta = beta;
  options.normalization = normalization;
  return SmoothingNorm(mesh, options);
}

bool coupled(const SolveSummary& solved) { return solved.local_step && *solved.local_step == LocalStep::coupled; }

/// Ceres from the run's start and from its result, with `solve(start positions, start targets)`
/// for the objective of the run's local step.
template <class Solve>
Json reference_json(const SolveSummary& solved, const Energy& energy, const Solve& solve) {
  // The start's targets: each element fitted to its own F (where the coupled run starts too);
  // the result's: the run's own, c = F - r.
  const Eigen::MatrixXd start_targets = assemble_target(energy, solved.start);
  const Eigen::MatrixXd result_targets =
      times(assemble_operator(energy), unknowns_from_positions(energy, solved.result.positions)) - solved.result.residual;
  Json out = {{"method", "ceres"}, {"objective", coupled(solved) ? "joint" : "rotations eliminated"}};
  out.update(run_json(solve(solved.start, start_targets), solved.energy_history));
  out["from_result"] = run_json(solve(solved.result.positions, result_targets), solved.energy_history);
  return out;
}

}  // namespace

Json planar_arap_reference(const Mesh& planar, const HandleSet& handles, double beta, BetaNormalization normalization,
                           const SolveSummary& solved) {
  const SmoothingNorm norm = norm_of(planar, beta, normalization);
  const VertexConstraints constraints = VertexConstraints::hard(handles.vertices);
  const PlanarArapEnergy energy(planar);
  return reference_json(solved, energy, [&](const Eigen::MatrixXd& start, const Eigen::MatrixXd& targets) {
    if (coupled(solved))
      return minimize_joint_rotations_with_ceres(energy, norm, constraints, handles.positions, Eigen::MatrixXd(), start,
                                                 targets).result;
    return minimize_with_ceres(PlanarArapResidual(planar), norm, constraints, handles.positions, Eigen::MatrixXd(), start);
  });
}

Json surface_arap_reference(const Mesh& surface, const HandleSet& hard, const HandleSet& soft, double soft_weight,
                            double beta, BetaNormalization normalization, const SolveSummary& solved) {
  const SmoothingNorm norm = norm_of(surface, beta, normalization);
  const VertexConstraints constraints = VertexConstraints::of(hard, soft, soft_weight);
  const SurfaceArapEnergy energy(surface);
  return reference_json(solved, energy, [&](const Eigen::MatrixXd& start, const Eigen::MatrixXd& targets) {
    if (coupled(solved))
      return minimize_joint_rotations_with_ceres(energy, norm, constraints, hard.positions, soft.positions, start, targets)
          .result;
    return minimize_with_ceres(SurfaceArapResidual(surface), norm, constraints, hard.positions, soft.positions, start);
  });
}

}  // namespace sqe::cli
