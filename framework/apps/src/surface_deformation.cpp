#include "sqe/apps/surface_deformation.h"

#include <Eigen/Geometry>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "sqe/apps/per_vertex_deformation.h"
#include "sqe/backends.h"
#include "sqe/energies/surface_geometry.h"
#include "sqe/errors.h"

namespace sqe {

std::pair<Eigen::Matrix3d, Eigen::Vector3d> best_rigid_fit(const Eigen::MatrixXd& points, const Eigen::MatrixXd& targets) {
  if (points.rows() != targets.rows() || points.cols() != 3 || targets.cols() != 3 || points.rows() == 0)
    throw InvalidArgument("best_rigid_fit needs k x 3 points and targets, k >= 1");
  // Umeyama's least-squares rigid motion (no scaling, det R = +1), points as columns.
  const Eigen::Matrix4d T = Eigen::umeyama(points.transpose(), targets.transpose(), /*with_scaling=*/false);
  return {T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>()};
}

Eigen::MatrixXd deformation_start(const Mesh& mesh, const HandleSet& hard, const HandleSet& soft, SurfaceStart init) {
  Eigen::MatrixXd start = mesh.vertices;
  if (init == SurfaceStart::rigid_fit) {
    Eigen::MatrixXd from(hard.vertices.size() + soft.vertices.size(), 3), to(from.rows(), 3);
    Index k = 0;
    for (const HandleSet* h : {&hard, &soft})
      for (size_t i = 0; i < h->vertices.size(); ++i, ++k) {
        from.row(k) = mesh.vertices.row(h->vertices[i]);
        to.row(k) = h->positions.row(static_cast<Index>(i));
      }
    if (k > 0) {
      const auto [R, t] = best_rigid_fit(from, to);
      start = (mesh.vertices * R.transpose()).rowwise() + t.transpose();
    }
  }
  for (size_t h = 0; h < hard.vertices.size(); ++h) start.row(hard.vertices[h]) = hard.positions.row(static_cast<Index>(h));
  return start;
}

SurfaceDeformResult deform_surface(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                                   const SurfaceDeformOptions& options) {
  if (surface.simplex_size() != 3 || surface.dimension() != 3)
    throw MeshError("surface deformation needs a triangle mesh with 3 coordinates per vertex");
  if (!has_positions_of(hard, 3) || !has_positions_of(soft, 3))
    throw InvalidArgument("surface handles need one 3D position per vertex");
  if (!(options.soft_weight > 0.0)) throw InvalidArgument("soft handle weight must be > 0");
  SurfaceDeformResult out;
  auto record_handle_residual = [&] {
    out.max_handle_residual =
        std::max(max_handle_residual(out.result.positions, hard), max_handle_residual(out.result.positions, soft));
  };
  const EnergyDescription description = find_energy(options.energy, MeshKind::surface);
  const auto energy = make_energy(description, surface, options.energy_parameters);
  if (description.discretisation == Discretisation::per_vertex) {
    LaplacianDeformOptions laplacian;
    laplacian.norm = options.norm;
    laplacian.solver = options.solver;
    laplacian.soft_weight = options.soft_weight;
    static_cast<SolveSummary&>(out) = deform_per_vertex(*energy, hard, soft, laplacian, options.energy);
    record_handle_residual();
    return out;
  }
  const SmoothingNorm norm(surface, options.norm);
  const VertexConstraints constraints = VertexConstraints::of(hard, soft, options.soft_weight);
  const EnergyMinimizer minimizer(*energy, norm, constraints, options.solver);
  const Eigen::MatrixXd start = deformation_start(surface, hard, soft, options.init);
  minimize_into(out, description.solve, minimizer, start, hard.positions, soft.positions, options.iteration,
                options.energy + " surface");
  record_handle_residual();
  return out;
}

}  // namespace sqe
