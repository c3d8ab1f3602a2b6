#include "reference_gap.h"

#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/smoothing_norm.h"

namespace sqe::cli {

nlohmann::ordered_json reference_gap(const EnergyDescription& energy, const EnergyParameters& parameters,
                                     const Mesh& mesh, const HandleSet& hard, const HandleSet& soft, double soft_weight,
                                     double beta, BetaNormalization normalization, const std::vector<double>& history,
                                     const Eigen::MatrixXd& start) {
  if (!energy.reference) throw InvalidArgument("energy '" + energy.name + "' has no reference");
  SmoothingNormOptions options;
  options.beta = beta;
  options.normalization = normalization;
  const SmoothingNorm norm(mesh, options);
  const VertexConstraints constraints = VertexConstraints::of(hard, soft, soft_weight);
  const Eigen::MatrixXd soft_positions = soft.vertices.empty() ? Eigen::MatrixXd() : soft.positions;
  const ReferenceSolution reference =
      energy.reference(mesh, parameters, norm, constraints, hard.positions, soft_positions, start);
  nlohmann::ordered_json gap = nlohmann::ordered_json::array();
  for (double e : history) gap.push_back((e - reference.energy) / reference.energy);
  return {{"method", "ceres"},
          {"energy", reference.energy},
          {"iterations", reference.iterations},
          {"converged", reference.converged},
          {"seconds", reference.seconds},
          {"gap", gap}};
}

}  // namespace sqe::cli
