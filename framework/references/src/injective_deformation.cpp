#include "sqe/references/injective_deformation.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/topology.h"

#include <Eigen/SparseCholesky>

namespace sqe {
namespace {

/// The energy density ||F||^2 + ||F^-1||^2 = ||F||^2 (1 + 1 / det^2) of a 2 x 2 gradient and, when
/// `gradient` is not null, its derivative 2 F (1 + 1 / det^2) - 2 ||F||^2 det^-3 cof(F) (cof(F) is
/// the derivative of det). False when det F <= 0: the barrier, not a value.
bool density(const Eigen::Matrix2d& F, double& value, Eigen::Matrix2d* gradient) {
  const double det = F.determinant();
  if (!(det > 0)) return false;
  const double frobenius = F.squaredNorm(), inverse_det2 = 1.0 / (det * det);
  value = frobenius * (1.0 + inverse_det2);
  if (!std::isfinite(value)) return false;
  if (gradient) {
    Eigen::Matrix2d cofactor;
    cofactor << F(1, 1), -F(1, 0), -F(0, 1), F(0, 0);
    *gradient = 2.0 * (1.0 + inverse_det2) * F - 2.0 * frobenius * inverse_det2 / det * cofactor;
  }
  return true;
}

/// Per-element data: the gradient operators G_t (2 x 3, in the plane or in the triangle's own
/// frame) and the weights A_t / sum A.
struct Elements {
  const Mesh& mesh;
  std::vector<Eigen::Matrix<double, 2, 3>> gradients;
  Eigen::VectorXd weights;
  /// A planar mesh: G_t in the plane's coordinates.
  explicit Elements(const Mesh& planar) : mesh(planar) {
    const ElementGradients all(planar);
    gradients.resize(static_cast<size_t>(planar.element_count()));
    for (Index t = 0; t < planar.element_count(); ++t) gradients[static_cast<size_t>(t)] = all.fixed<2, 3>(t);
    weights = element_measures(planar);
    weights /= weights.sum();
  }
  /// A surface: G_t in the frame (e1, e2) of each triangle, e1 along its first edge, e2 = n x e1,
  /// so a UV map with det F_t > 0 keeps the triangle's orientation (counter-clockwise about n).
  Elements(const Mesh& surface, bool /*own_frames*/) : mesh(surface) {
    gradients.resize(static_cast<size_t>(surface.element_count()));
    for (Index t = 0; t < surface.element_count(); ++t) {
      const Eigen::Vector3d a = surface.vertices.row(surface.elements(t, 0)), b = surface.vertices.row(surface.elements(t, 1)),
                            c = surface.vertices.row(surface.elements(t, 2));
      const Eigen::Vector3d e1 = (b - a).normalized(), n = (b - a).cross(c - a);
      const Eigen::Vector3d e2 = n.cross(e1).normalized();
      Eigen::Matrix2d edges;  // columns: the two edges from vertex 0 in the frame
      edges << (b - a).dot(e1), (c - a).dot(e1), 0.0, (c - a).dot(e2);
      Eigen::Matrix<double, 2, 3> d;
      d << -1, 1, 0, -1, 0, 1;
      gradients[static_cast<size_t>(t)] = edges.transpose().inverse() * d;
    }
    weights = element_measures(surface);
    weights /= weights.sum();
  }
  const Eigen::Matrix<double, 2, 3>& gradient_operator(Index t) const { return gradients[static_cast<size_t>(t)]; }
  Eigen::Matrix2d gradient_of(Index t, const Eigen::MatrixXd& positions) const {
    Eigen::Matrix<double, 3, 2> U;
    for (int j = 0; j < 3; ++j) U.row(j) = positions.row(mesh.elements(t, j));
    return gradient_operator(t) * U;
  }
  /// E_SD, or +inf at an inverted or degenerate triangle. Summed in element order: deterministic.
  double energy(const Eigen::MatrixXd& positions) const {
    double sum = 0, value = 0;
    for (Index t = 0; t < mesh.element_count(); ++t) {
      if (!density(gradient_of(t, positions), value, nullptr)) return std::numeric_limits<double>::infinity();
      sum += weights(t) * value;
    }
    return sum;
  }
};

/// E_SD as a function of the free vertices' coordinates (x = (u_f0, v_f0, u_f1, ...)), the hard
/// handles held where `positions` has them.
class SymmetricDirichlet final : public ceres::FirstOrderFunction {
 public:
  SymmetricDirichlet(const Elements& elements, const Eigen::MatrixXd& positions, const std::vector<Index>& free_index)
      : elements_(elements), positions_(positions), free_index_(free_index) {
    for (Index v = 0; v < static_cast<Index>(free_index.size()); ++v)
      if (free_index[static_cast<size_t>(v)] >= 0) ++free_count_;
  }
  int NumParameters() const override { return static_cast<int>(2 * free_count_); }

  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    Eigen::MatrixXd U = positions_;
    scatter(x, U);
    if (gradient) std::fill(gradient, gradient + NumParameters(), 0.0);
    const Mesh& mesh = elements_.mesh;
    double sum = 0, value = 0;
    Eigen::Matrix2d dF;
    for (Index t = 0; t < mesh.element_count(); ++t) {
      if (!density(elements_.gradient_of(t, U), value, gradient ? &dF : nullptr)) return false;  // backtrack
      sum += elements_.weights(t) * value;
      if (!gradient) continue;
      // dE/dU_t = G_t^T dE/dF_t: 3 x 2, row j = vertex j of the element.
      const Eigen::Matrix<double, 3, 2> dU = elements_.weights(t) * elements_.gradient_operator(t).transpose() * dF;
      for (int j = 0; j < 3; ++j) {
        const Index f = free_index_[static_cast<size_t>(mesh.elements(t, j))];
        if (f < 0) continue;
        gradient[2 * f] += dU(j, 0);
        gradient[2 * f + 1] += dU(j, 1);
      }
    }
    *cost = sum;
    return std::isfinite(sum);
  }

  void gather(const Eigen::MatrixXd& U, double* x) const {
    for (size_t v = 0; v < free_index_.size(); ++v)
      if (free_index_[v] >= 0) {
        x[2 * free_index_[v]] = U(static_cast<Index>(v), 0);
        x[2 * free_index_[v] + 1] = U(static_cast<Index>(v), 1);
      }
  }
  void scatter(const double* x, Eigen::MatrixXd& U) const {
    for (size_t v = 0; v < free_index_.size(); ++v)
      if (free_index_[v] >= 0) {
        U(static_cast<Index>(v), 0) = x[2 * free_index_[v]];
        U(static_cast<Index>(v), 1) = x[2 * free_index_[v] + 1];
      }
  }

 private:
  const Elements& elements_;
  const Eigen::MatrixXd positions_;  // the handles' current places (free entries are overwritten)
  const std::vector<Index>& free_index_;
  Index free_count_ = 0;
};

double min_area_ratio(const Elements& elements, const Eigen::MatrixXd& positions) {
  double ratio = std::numeric_limits<double>::infinity();
  for (Index t = 0; t < elements.mesh.element_count(); ++t)
    ratio = std::min(ratio, elements.gradient_of(t, positions).determinant());
  return ratio;
}

/// Minimises E_SD over the free vertices of `positions` (|V| x 2, updated) by L-BFGS, at most
/// `iterations` steps; returns Ceres' summary.
ceres::GradientProblemSolver::Summary relax(const Elements& elements, Eigen::MatrixXd& positions,
                                            const std::vector<Index>& free_index, Index free_count, int iterations,
                                            const InjectiveOptions& options) {
  auto* function = new SymmetricDirichlet(elements, positions, free_index);  // owned by the problem
  const ceres::GradientProblem problem(function);
  std::vector<double> x(static_cast<size_t>(2 * free_count));
  function->gather(positions, x.data());
  ceres::GradientProblemSolver::Options solver;
  solver.line_search_direction_type = ceres::LBFGS;
  solver.max_num_iterations = iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver, problem, x.data(), &summary);
  function->scatter(x.data(), positions);
  return summary;
}

}  // namespace

std::string InjectiveOptions::validate() const {
  std::ostringstream out;
  if (!(max_stage_step > 0 && max_stage_step <= 1)) out << "max_stage_step must be in (0, 1], got " << max_stage_step;
  else if (!(min_stage_step > 0 && min_stage_step < 1)) out << "min_stage_step must be in (0, 1), got " << min_stage_step;
  else if (iterations_per_stage < 1) out << "iterations_per_stage must be >= 1, got " << iterations_per_stage;
  else if (final_iterations < 1) out << "final_iterations must be >= 1, got " << final_iterations;
  else if (!(function_tolerance >= 0 && function_tolerance < 1))
    out << "function_tolerance must be in [0, 1), got " << function_tolerance;
  else if (!(gradient_tolerance >= 0 && std::isfinite(gradient_tolerance)))
    out << "gradient_tolerance must be finite and >= 0, got " << gradient_tolerance;
  return out.str();
}

double symmetric_dirichlet_energy(const Mesh& rest, const Eigen::MatrixXd& positions) {
  if (rest.simplex_size() != 3 || positions.rows() != rest.vertex_count() || positions.cols() != 2)
    throw InvalidArgument("symmetric_dirichlet_energy needs a triangle mesh and |V| x 2 positions");
  return rest.is_planar() ? Elements(rest).energy(positions) : Elements(rest, true).energy(positions);
}

InjectiveResult injective_planar_deformation(const Mesh& rest, const HandleSet& handles, const InjectiveOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  if (const std::string error = options.validate(); !error.empty()) throw InvalidArgument("injective reference: " + error);
  if (!rest.is_planar()) throw InvalidArgument("the injective reference needs a planar triangle mesh");
  if (!has_positions_of(handles, 2))
    throw InvalidArgument("the injective reference needs one 2D target per handle");
  const Elements elements(rest);
  for (Index t = 0; t < rest.element_count(); ++t)
    if (!(signed_area(rest.vertices.row(rest.elements(t, 0)), rest.vertices.row(rest.elements(t, 1)),
                      rest.vertices.row(rest.elements(t, 2))) > 0))
      throw InvalidArgument("the injective reference needs counter-clockwise rest triangles; triangle " +
                            std::to_string(t) + " is not");
  std::vector<Index> free_index(static_cast<size_t>(rest.vertex_count()), 0);
  for (Index v : handles.vertices) {
    if (v < 0 || v >= rest.vertex_count()) throw InvalidArgument("handle vertex " + std::to_string(v) + " is out of range");
    free_index[static_cast<size_t>(v)] = -1;
  }
  Index free_count = 0;
  for (Index& f : free_index)
    if (f == 0) f = free_count++;
  Eigen::MatrixXd from(static_cast<Index>(handles.vertices.size()), 2);
  for (size_t h = 0; h < handles.vertices.size(); ++h) from.row(static_cast<Index>(h)) = rest.vertices.row(handles.vertices[h]);

  InjectiveResult result;
  Eigen::MatrixXd positions = rest.vertices;
  double fraction = 0, step = options.max_stage_step;
  while (true) {
    const double next = std::min(1.0, fraction + step);
    Eigen::MatrixXd trial = positions;
    for (size_t h = 0; h < handles.vertices.size(); ++h) {
      const Index row = static_cast<Index>(h);
      trial.row(handles.vertices[h]) =
          next >= 1.0 ? handles.positions.row(row)  // exactly on target, not within round-off
                      : Eigen::RowVector2d(from.row(row) + next * (handles.positions.row(row) - from.row(row)));
    }
    if (!std::isfinite(elements.energy(trial))) {
      step /= 2;
      if (step < options.min_stage_step)
        throw SolverError("injective reference: the handles cannot move past " + std::to_string(fraction) +
                          " of their way without inverting a triangle");
      continue;
    }
    positions = std::move(trial);
    fraction = next;
    ++result.stages;
    const bool last = fraction >= 1.0;
    if (free_count > 0) {
      const ceres::GradientProblemSolver::Summary summary = relax(
          elements, positions, free_index, free_count, last ? options.final_iterations : options.iterations_per_stage, options);
      result.iterations += static_cast<int>(summary.iterations.size());
      if (last) {
        result.converged = summary.termination_type == ceres::CONVERGENCE;
        result.message = summary.message;
      }
    } else if (last) {
      result.converged = true;
      result.message = "every vertex is a handle";
    }
    if (last) break;
    step = std::min(options.max_stage_step, 2 * step);
  }
  result.positions = std::move(positions);
  result.energy = elements.energy(result.positions);
  result.min_area_ratio = min_area_ratio(elements, result.positions);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

Eigen::MatrixXd tutte_disk_map(const Mesh& disk) {
  const std::vector<std::vector<Index>> loops = boundary_loops(disk);
  if (loops.size() != 1) throw MeshError("a Tutte map needs a disk: one boundary loop, got " + std::to_string(loops.size()));
  const std::vector<Index>& loop = loops.front();
  const Index n = disk.vertex_count();
  // Boundary on the unit circle by arc length.
  std::vector<double> arc(loop.size() + 1, 0.0);
  for (size_t i = 0; i < loop.size(); ++i)
    arc[i + 1] = arc[i] + (disk.vertices.row(loop[(i + 1) % loop.size()]) - disk.vertices.row(loop[i])).norm();
  Eigen::MatrixXd uv = Eigen::MatrixXd::Zero(n, 2);
  std::vector<char> on_boundary(static_cast<size_t>(n), 0);
  for (size_t i = 0; i < loop.size(); ++i) {
    const double angle = 2 * M_PI * arc[i] / arc.back();
    uv.row(loop[i]) << std::cos(angle), std::sin(angle);
    on_boundary[static_cast<size_t>(loop[i])] = 1;
  }
  // Interior: every vertex the mean of its neighbours (uniform weights: a convex combination,
  // so the map is a bijection onto the disk, Tutte 1963 / Floater 2003).
  std::vector<Index> interior_index(static_cast<size_t>(n), -1);
  Index interior = 0;
  for (Index v = 0; v < n; ++v)
    if (!on_boundary[static_cast<size_t>(v)]) interior_index[static_cast<size_t>(v)] = interior++;
  if (interior == 0) return uv;
  std::vector<std::pair<Index, Index>> edges;
  for (Index t = 0; t < disk.element_count(); ++t)
    for (int j = 0; j < 3; ++j) {
      const Index a = disk.elements(t, j), b = disk.elements(t, (j + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(interior, 2);
  for (const auto& [a, b] : edges)
    for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
      const Index row = interior_index[static_cast<size_t>(from)];
      if (row < 0) continue;
      entries.emplace_back(row, row, 1.0);
      const Index column = interior_index[static_cast<size_t>(to)];
      if (column >= 0) entries.emplace_back(row, column, -1.0);
      else rhs.row(row) += uv.row(to);
    }
  SparseMatrix L(interior, interior);
  L.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLDLT<SparseMatrix> solver(L);
  if (solver.info() != Eigen::Success) throw SolverError("Tutte map: the graph Laplacian could not be factorised");
  const Eigen::MatrixXd inner = solver.solve(rhs);
  for (Index v = 0; v < n; ++v)
    if (interior_index[static_cast<size_t>(v)] >= 0) uv.row(v) = inner.row(interior_index[static_cast<size_t>(v)]);
  return uv;
}

InjectiveResult injective_parametrization(const Mesh& disk, const InjectiveOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  if (const std::string error = options.validate(); !error.empty()) throw InvalidArgument("injective reference: " + error);
  if (disk.simplex_size() != 3 || disk.dimension() != 3)
    throw InvalidArgument("the injective parametrisation needs a triangle mesh with 3 coordinates per vertex");
  const Elements elements(disk, true);
  Eigen::MatrixXd uv = tutte_disk_map(disk);
  // The circle's orientation is the loop's: mirror when it makes the triangles negative.
  if (elements.gradient_of(0, uv).determinant() < 0) uv.col(1) *= -1;
  if (!std::isfinite(elements.energy(uv)))
    throw SolverError("injective reference: the Tutte map inverts a triangle (is the surface consistently oriented?)");
  std::vector<Index> free_index(static_cast<size_t>(disk.vertex_count()));
  for (Index v = 0; v < disk.vertex_count(); ++v) free_index[static_cast<size_t>(v)] = v;
  InjectiveResult result;
  const ceres::GradientProblemSolver::Summary summary =
      relax(elements, uv, free_index, disk.vertex_count(), options.final_iterations, options);
  result.stages = 1;
  result.iterations = static_cast<int>(summary.iterations.size());
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.message = summary.message;
  result.positions = std::move(uv);
  result.energy = elements.energy(result.positions);
  result.min_area_ratio = min_area_ratio(elements, result.positions);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace sqe
