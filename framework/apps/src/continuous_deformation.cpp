#include "sqe/apps/continuous_deformation.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "sqe/energies/akap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

ShapeQuality shape_quality(const Mesh& rest, const Eigen::MatrixXd& positions) {
  if (!rest.is_planar() && !rest.is_tetrahedral())
    throw InvalidArgument("shape_quality needs a planar triangle mesh or a tet mesh");
  if (positions.rows() != rest.vertex_count() || positions.cols() != rest.dimension())
    throw InvalidArgument("shape_quality: positions must be |V| x " + std::to_string(rest.dimension()));
  ShapeQuality q;
  if (rest.is_planar()) {
    q.flipped = flipped_triangles(rest, positions);
    PlanarDistortion d = planar_distortion(rest, positions);
    q.isometric = std::move(d.isometric_per_element);
    q.isometric_summary = d.isometric;
    return q;
  }
  const double inf = std::numeric_limits<double>::infinity();
  q.isometric.resize(rest.element_count());
  for (Index t = 0; t < rest.element_count(); ++t) {
    Eigen::Matrix<double, 4, 3> U;
    for (int j = 0; j < 4; ++j) U.row(j) = positions.row(rest.elements(t, j));
    Eigen::Matrix<double, 3, 4> gradient;
    element_gradient_into(rest, t, gradient);
    const Eigen::Matrix3d F = gradient * U;  // transpose of the deformation gradient
    const Eigen::Vector3d sigma = Eigen::JacobiSVD<Eigen::Matrix3d>(F).singularValues();
    q.isometric(t) = sigma(2) > 0 ? std::max(sigma(0), 1.0 / sigma(2)) : inf;
    if (!(F.determinant() > 0)) q.flipped.push_back(t);  // rest tets have positive volume
  }
  q.isometric_summary = summarize(q.isometric, element_measures(rest));
  return q;
}

namespace {

using Clock = std::chrono::steady_clock;

/// A piece of a time step that no keyframe cuts: its stages see one segment of every path.
struct Interval {
  double begin = 0, end = 0;
};

}  // namespace

namespace detail {

/// The velocity solves of one flow: the minimizer is made at the first solve (analysis and
/// factorisation) and refactorised for the AKAP energy of every later shape.
class VelocitySolver {
 public:
  VelocitySolver(const Mesh& rest, const HandlePaths& paths, const FlowOptions& options)
      : rest_(rest), paths_(paths), options_(options), handles_(paths.handle_vertices()),
        norm_(std::make_unique<SmoothingNorm>(rest, options.norm)) {
    every_vertex_ = static_cast<Index>(handles_.size()) == rest.vertex_count();
  }

  /// W_n of `options` from now on; a velocity system made already is refactorised with it.
  void set_norm(const SmoothingNormOptions& options) {
    auto norm = std::make_unique<SmoothingNorm>(rest_, options);
    if (minimizer_) minimizer_->refactorize(*norm);
    norm_ = std::move(norm);
  }

  /// Puts the handles of `x` (|V| x dim) on their paths at time s.
  void place_handles(double s, Eigen::MatrixXd& x) const {
    const Eigen::MatrixXd p = paths_.positions(s);
    for (size_t h = 0; h < handles_.size(); ++h) x.row(handles_[h]) = p.row(static_cast<Index>(h));
  }

  /// The velocity field at time s on shape x (handles placed already): |V| x dim. `record`
  /// receives its energies when not null.
  Eigen::MatrixXd velocity(double s, const Interval& interval, const Eigen::MatrixXd& x, FlowStep* record, int step) {
    auto energy = make_akap_energy(rest_, x);
    const Eigen::MatrixXd handle_velocities = paths_.velocities_within(s, interval.begin, interval.end);
    Eigen::MatrixXd v;
    if (every_vertex_) {
      v.resize(rest_.vertex_count(), rest_.dimension());
      for (size_t h = 0; h < handles_.size(); ++h) v.row(handles_[h]) = handle_velocities.row(static_cast<Index>(h));
      if (record) fill(*record, evaluate_energy(*energy, *norm_, v));
      energy_ = std::move(energy);
      return v;
    }
    if (!minimizer_) {
      minimizer_ = std::make_unique<EnergyMinimizer>(*energy, *norm_, VertexConstraints::hard(handles_), options_.solver);
    } else {
      minimizer_->refactorize(*energy);
    }
    energy_ = std::move(energy);  // the minimizer refers to it now; the previous one may go
    if (!minimizer_->factorization_status().success)
      throw SolverError("flow step " + std::to_string(step) + ": the velocity system could not be factorised: " +
                        minimizer_->factorization_status().message);
    const MinimizerResult solved = minimizer_->solve(handle_velocities);
    if (!solved.status.success)
      throw SolverError("flow step " + std::to_string(step) + ": the velocity solve failed: " + solved.status.message);
    if (record) fill(*record, solved);
    return solved.positions;
  }

  int analyses() const { return minimizer_ ? minimizer_->problem().analysis_count() : 0; }
  int factorizations() const { return minimizer_ ? minimizer_->factorization_count() : 0; }
  const std::vector<Index>& handles() const { return handles_; }

 private:
  static void fill(FlowStep& record, const MinimizerResult& r) {
    record.energy = r.energy;
    record.integral_energy = r.integral_energy;
    record.variation_energy = r.variation_energy;
  }

  const Mesh& rest_;
  const HandlePaths& paths_;
  const FlowOptions& options_;
  std::vector<Index> handles_;
  std::unique_ptr<SmoothingNorm> norm_;
  bool every_vertex_ = false;
  std::unique_ptr<Energy> energy_;  // the energy the minimizer refers to
  std::unique_ptr<EnergyMinimizer> minimizer_;
};

}  // namespace detail

FlowProblem::FlowProblem(const Mesh& rest, const HandlePaths& paths, const FlowOptions& options)
    : rest_(rest), paths_(paths), options_(options) {
  if (!rest_.is_planar() && !rest_.is_tetrahedral())
    throw MeshError("continuous deformation needs a planar triangle mesh or a tetrahedral mesh, not a surface");
  if (options_.steps < 1) throw InvalidArgument("the flow needs steps >= 1, got " + std::to_string(options_.steps));
  check_norm_options(options_.norm);
  check_paths(paths_);
  solver_ = std::make_unique<detail::VelocitySolver>(rest_, paths_, options_);
}

FlowProblem::~FlowProblem() = default;

void FlowProblem::check_paths(const HandlePaths& paths) const {
  if (paths.dimension != rest_.dimension())
    throw InvalidArgument("the handle paths are " + std::to_string(paths.dimension) + "D, the mesh " +
                          std::to_string(rest_.dimension()) + "D");
  const std::vector<Index> handles = paths.handle_vertices();
  if (handles.empty()) throw InvalidArgument("the flow needs handles: the path file has none");
  check_constraints_fix_kernel(rest_, handles, rest_.dimension() == 2 ? 2 : 3);
}

int FlowProblem::analysis_count() const { return analyses_before_ + solver_->analyses(); }
int FlowProblem::factorization_count() const { return factorizations_before_ + solver_->factorizations(); }

void FlowProblem::set_beta(double beta) {
  SmoothingNormOptions norm = options_.norm;
  norm.beta = beta;
  set_norm_options(norm);
}

void FlowProblem::set_norm_options(const SmoothingNormOptions& norm) {
  check_norm_options(norm);
  solver_->set_norm(norm);
  options_.norm = norm;
}

void FlowProblem::set_paths(const HandlePaths& paths) {
  check_paths(paths);
  const bool same_handles = paths.handle_vertices() == paths_.handle_vertices();
  paths_ = paths;
  if (same_handles) return;
  analyses_before_ += solver_->analyses();
  factorizations_before_ += solver_->factorizations();
  solver_ = std::make_unique<detail::VelocitySolver>(rest_, paths_, options_);
}

FlowResult FlowProblem::solve(const ProgressCallback& progress) {
  const auto start = Clock::now();
  auto heard = [&](int step, double objective) {
    if (!progress) return true;
    ProblemProgress p;
    p.stage = "flow";
    p.step = step;
    p.steps = options_.steps;
    p.objective = objective;
    p.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return progress(p);
  };
  FlowResult result;
  Eigen::MatrixXd x = rest_.vertices;
  result.stopped = !heard(0, std::numeric_limits<double>::quiet_NaN());
  detail::VelocitySolver& solver = *solver_;
  for (int k = 0; k < options_.steps && !result.stopped; ++k) {
    const auto step_start = Clock::now();
    const double s = static_cast<double>(k) / options_.steps;
    FlowStep record;
    record.step = k + 1;
    record.time = static_cast<double>(k + 1) / options_.steps;  // 1 exactly at the end
    // The step in pieces at the keyframes inside it: a handle's velocity jumps there, and an
    // integrator sees a smooth field only within one piece.
    std::vector<double> cuts = paths_.keyframe_times_inside(s, record.time);
    cuts.insert(cuts.begin(), s);
    cuts.push_back(record.time);
    for (size_t p = 0; p + 1 < cuts.size(); ++p) {
      const Interval piece{cuts[p], cuts[p + 1]};
      const double dt = piece.end - piece.begin;
      solver.place_handles(piece.begin, x);
      const Eigen::MatrixXd k1 = solver.velocity(piece.begin, piece, x, p == 0 ? &record : nullptr, k + 1);
      if (options_.integrator == FlowIntegrator::euler) {
        x += dt * k1;
        continue;
      }
      const double middle = piece.begin + 0.5 * dt;
      Eigen::MatrixXd stage = x + 0.5 * dt * k1;
      solver.place_handles(middle, stage);
      const Eigen::MatrixXd k2 = solver.velocity(middle, piece, stage, nullptr, k + 1);
      stage = x + 0.5 * dt * k2;
      solver.place_handles(middle, stage);
      const Eigen::MatrixXd k3 = solver.velocity(middle, piece, stage, nullptr, k + 1);
      stage = x + dt * k3;
      solver.place_handles(piece.end, stage);
      const Eigen::MatrixXd k4 = solver.velocity(piece.end, piece, stage, nullptr, k + 1);
      x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    solver.place_handles(record.time, x);  // handles end each step exactly on their paths
    const ShapeQuality quality = shape_quality(rest_, x);
    record.flips = static_cast<Index>(quality.flipped.size());
    record.isometric = quality.isometric_summary;
    record.analyses = analysis_count();
    record.factorizations = factorization_count();
    record.seconds = std::chrono::duration<double>(Clock::now() - step_start).count();
    if (options_.on_step) options_.on_step(record, x);
    result.steps.push_back(record);
    result.stopped = k + 1 < options_.steps && !heard(k + 1, record.energy);
  }
  result.positions = x;
  result.quality = shape_quality(rest_, x);
  result.analyses = analysis_count();
  result.factorizations = factorization_count();
  const double end = result.steps.empty() ? 0.0 : result.steps.back().time;
  const Eigen::MatrixXd targets = paths_.positions(end);
  for (size_t i = 0; i < solver.handles().size(); ++i)
    result.max_handle_error =
        std::max(result.max_handle_error, (x.row(solver.handles()[i]) - targets.row(static_cast<Index>(i))).norm());
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

FlowResult continuous_deformation(const Mesh& rest, const HandlePaths& paths, const FlowOptions& options) {
  return FlowProblem(rest, paths, options).solve();
}

}  // namespace sqe
