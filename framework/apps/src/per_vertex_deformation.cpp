#include "sqe/apps/per_vertex_deformation.h"

#include "sqe/apps/registered_energy.h"
#include "sqe/backends.h"
#include "sqe/energies/laplacian_editing.h"
#include "sqe/errors.h"
#include "sqe/piecewise_linear_norm.h"

namespace sqe {

Eigen::VectorXd vertex_shares_to_elements(const Mesh& mesh, const Eigen::VectorXd& vertex_values) {
  if (vertex_values.size() != mesh.vertex_count())
    throw InvalidArgument("vertex_shares_to_elements needs one value per vertex");
  const Eigen::VectorXd area = element_measures(mesh);
  Eigen::VectorXd around = Eigen::VectorXd::Zero(mesh.vertex_count());
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int a = 0; a < mesh.simplex_size(); ++a) around(mesh.elements(t, a)) += area(t);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(mesh.element_count());
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int a = 0; a < mesh.simplex_size(); ++a) {
      const Index v = mesh.elements(t, a);
      if (around(v) > 0) out(t) += vertex_values(v) * area(t) / around(v);
    }
  return out;
}

SolveSummary deform_per_vertex(const Energy& energy, const HandleSet& hard, const HandleSet& soft,
                               const LaplacianDeformOptions& options, const std::string& stage) {
  const Mesh& mesh = energy.mesh();
  const int d = mesh.dimension();
  if (!has_positions_of(hard, d) || !has_positions_of(soft, d))
    throw InvalidArgument(stage + " handles need one position of " + std::to_string(d) + " coordinates per vertex");
  if (!(options.soft_weight > 0.0)) throw InvalidArgument("soft handle weight must be > 0");
  if (options.norm.facet_weights.size() != 0)
    throw InvalidArgument(stage + ": facet weights are for the per-element W_n, not the per-vertex one");
  const PiecewiseLinearSmoothingNorm norm(
      mesh, PiecewiseLinearSmoothingNormOptions{options.norm.beta, options.norm.scale_invariant, options.norm.normalization});
  const EnergyMinimizer minimizer(energy, norm, VertexConstraints::of(hard, soft, options.soft_weight), options.solver);
  SolveSummary out;
  solve_linear_into(out, minimizer, hard.positions, soft.positions, stage);
  out.result.element_energy = vertex_shares_to_elements(mesh, out.result.element_energy);
  return out;
}

SolveSummary deform_laplacian(const Mesh& mesh, const HandleSet& hard, const HandleSet& soft,
                              const LaplacianDeformOptions& options) {
  return deform_per_vertex(LaplacianEditingEnergy(mesh), hard, soft, options, "laplacian");
}

}  // namespace sqe
