#include "sqe/apps/surface_deformation.h"

#include <Eigen/Geometry>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "sqe/apps/per_vertex_deformation.h"
#include "sqe/apps/problems.h"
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

namespace {

/// The registered surface energy of `options`, checked as deform_surface checks it.
EnergyDescription surface_description(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                                      const SurfaceDeformOptions& options) {
  if (surface.simplex_size() != 3 || surface.dimension() != 3)
    throw MeshError("surface deformation needs a triangle mesh with 3 coordinates per vertex");
  if (!has_positions_of(hard, 3) || !has_positions_of(soft, 3))
    throw InvalidArgument("surface handles need one 3D position per vertex");
  if (!(options.soft_weight > 0.0)) throw InvalidArgument("soft handle weight must be > 0");
  return find_energy(options.energy, MeshKind::surface);
}

}  // namespace

ProblemOptions deformation_problem_options(const EnergyParameters& parameters, const SmoothingNormOptions& norm,
                                           const SolverOptions& solver, const LocalGlobalOptions& iteration,
                                           double soft_weight, const EditOptions& edit) {
  ProblemOptions p;
  p.edit = edit;
  p.energy_parameters = parameters;
  p.norm = norm;
  p.solver = solver;
  p.iteration = iteration;
  p.soft_weight = soft_weight;
  return p;
}

SurfaceProblem::SurfaceProblem(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                               const SurfaceDeformOptions& options)
    : Problem(surface, surface_description(surface, hard, soft, options), hard, soft,
              deformation_problem_options(options.energy_parameters, options.norm, options.solver, options.iteration,
                                          options.soft_weight)),
      init_(options.init) {
  build();
}

std::string SurfaceProblem::stage() const {
  return description_.discretisation == Discretisation::per_vertex ? description_.name : description_.name + " surface";
}

Eigen::MatrixXd SurfaceProblem::default_start(SolveSummary&, const ProgressCallback&) {
  return deformation_start(mesh_, hard_, soft_, init_);
}

SurfaceDeformResult SurfaceProblem::solve(const ProgressCallback& progress) {
  SurfaceDeformResult out;
  static_cast<SolveSummary&>(out) = solve_summary(progress);
  if (out.result.positions.size() == 0) return out;  // stopped before a result
  if (description_.discretisation == Discretisation::per_vertex)
    out.result.element_energy = vertex_shares_to_elements(mesh_, out.result.element_energy);
  out.max_handle_residual = handle_residual(out.result.positions);
  return out;
}

SurfaceDeformResult deform_surface(const Mesh& surface, const HandleSet& hard, const HandleSet& soft,
                                   const SurfaceDeformOptions& options) {
  return SurfaceProblem(surface, hard, soft, options).solve();
}

}  // namespace sqe
