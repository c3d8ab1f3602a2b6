#include "reference_gap.h"

#include "sqe/energy_minimizer.h"
#include "sqe/smoothing_norm.h"
#include "sqe/references/ceres_minimizer.h"
#include "sqe/references/planar_arap_reference.h"
#include "sqe/references/surface_arap_reference.h"

namespace sqe::cli {
namespace {

nlohmann::ordered_json gap_json(const ReferenceResult& reference, const std::vector<double>& history) {
  nlohmann::ordered_json gap = nlohmann::ordered_json::array();
  for (double energy : history) gap.push_back((energy - reference.energy) / reference.energy);
  return {{"method", "ceres"},         {"energy", reference.energy},   {"iterations", reference.iterations},
          {"converged", reference.converged}, {"seconds", reference.seconds}, {"gap", gap}};
}

SmoothingNorm norm_of(const Mesh& mesh, double beta, BetaNormalization normalization) {
  SmoothingNormOptions options;
  options.beta = beta;
  options.normalization = normalization;
  return SmoothingNorm(mesh, options);
}

}  // namespace

nlohmann::ordered_json planar_arap_reference(const Mesh& planar, const HandleSet& handles, double beta, BetaNormalization normalization,
                                             const std::vector<double>& history, const Eigen::MatrixXd& start) {
  const ReferenceResult reference =
      minimize_with_ceres(PlanarArapResidual(planar), norm_of(planar, beta, normalization),
                          VertexConstraints::hard(handles.vertices), handles.positions, Eigen::MatrixXd(), start);
  return gap_json(reference, history);
}

nlohmann::ordered_json surface_arap_reference(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                                              double soft_weight, double beta, BetaNormalization normalization,
                                              const std::vector<double>& history, const Eigen::MatrixXd& start) {
  const ReferenceResult reference =
      minimize_with_ceres(SurfaceArapResidual(surface), norm_of(surface, beta, normalization),
                          VertexConstraints::of(hard, soft, soft_weight), hard.positions, soft.positions, start);
  return gap_json(reference, history);
}

}  // namespace sqe::cli
