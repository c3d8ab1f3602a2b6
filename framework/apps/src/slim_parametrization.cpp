#include "sqe/apps/slim_parametrization.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "sqe/energies/symmetric_dirichlet.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/topology.h"

namespace sqe {
namespace {

constexpr double kFlipFreeFraction = 0.8;  // of the largest flip-free step (Smith and Schaefer 2015)
constexpr double kArmijo = 1e-4;           // sufficient decrease: E(U + a D) <= E(U) + kArmijo a E'(U; D)
constexpr int kMaxHalvings = 60;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Smallest positive root of c + b s + q s^2 with c > 0; +infinity when there is none.
double smallest_positive_root(double c, double b, double q) {
  const double inf = std::numeric_limits<double>::infinity();
  const double scale = std::abs(b) + std::abs(c);
  if (std::abs(q) <= 1e-14 * scale) return b < 0.0 ? -c / b : inf;
  const double disc = b * b - 4.0 * q * c;
  if (disc < 0.0) return inf;  // no real root: the sign of c throughout
  const double h = -0.5 * (b + std::copysign(std::sqrt(disc), b));  // |h| > 0 as c != 0
  double best = inf;
  for (const double root : {h / q, c / h})
    if (root > 0.0 && root < best) best = root;
  return best;
}

}  // namespace

HandleSet boundary_on_circle(const Mesh& surface) {
  const auto loops = boundary_loops(surface);
  if (loops.size() != 1) throw MeshError("a disk map needs exactly one boundary loop, the mesh has " + std::to_string(loops.size()));
  const std::vector<Index>& loop = loops[0];
  std::vector<double> arc(loop.size() + 1, 0.0);
  for (size_t k = 0; k < loop.size(); ++k)
    arc[k + 1] = arc[k] + (surface.vertices.row(loop[(k + 1) % loop.size()]) - surface.vertices.row(loop[k])).norm();
  const double radius = std::sqrt(element_measures(surface).sum() / M_PI);
  HandleSet boundary;
  boundary.vertices = loop;
  boundary.positions.resize(static_cast<Index>(loop.size()), 2);
  for (size_t k = 0; k < loop.size(); ++k) {
    const double angle = 2.0 * M_PI * arc[k] / arc.back();
    boundary.positions.row(static_cast<Index>(k)) << radius * std::cos(angle), radius * std::sin(angle);
  }
  return boundary;
}

Eigen::MatrixXd tutte_disk_map(const Mesh& surface, TutteWeights weights, const SolverOptions& solver) {
  HandleSet boundary = boundary_on_circle(surface);
  const TutteEnergy tutte(surface, weights, 2);
  const SmoothingNorm area(surface, SmoothingNormOptions{});  // beta = 0: A_n
  const EnergyMinimizer minimizer(tutte, area, VertexConstraints::hard(boundary.vertices), solver);
  if (!minimizer.factorization_status().success) throw SolverError("tutte start: " + minimizer.factorization_status().message);
  MinimizerResult r = minimizer.solve(boundary.positions);
  if (!r.status.success) throw SolverError("tutte start: " + r.status.message);
  // The circle runs the way the boundary loop does; should that be clockwise as seen in the
  // triangles' own orientation, every triangle comes out mirrored: mirror the map back.
  double total = 0.0;
  for (Index t = 0; t < surface.element_count(); ++t)
    total += signed_area(r.positions.row(surface.elements(t, 0)), r.positions.row(surface.elements(t, 1)),
                         r.positions.row(surface.elements(t, 2)));
  if (total < 0.0) r.positions.col(1) *= -1.0;
  return r.positions;
}

double max_flip_free_step(const Mesh& surface, const Eigen::MatrixXd& uv, const Eigen::MatrixXd& direction) {
  double best = std::numeric_limits<double>::infinity();
  for (Index t = 0; t < surface.element_count(); ++t) {
    const Index i = surface.elements(t, 0), j = surface.elements(t, 1), k = surface.elements(t, 2);
    const Eigen::Vector2d e1 = (uv.row(j) - uv.row(i)).transpose(), e2 = (uv.row(k) - uv.row(i)).transpose();
    const Eigen::Vector2d f1 = (direction.row(j) - direction.row(i)).transpose(),
                          f2 = (direction.row(k) - direction.row(i)).transpose();
    const double root = smallest_positive_root(cross(e1, e2), cross(e1, f2) + cross(f1, e2), cross(f1, f2));
    if (root < best) best = root;
  }
  return best;
}

SlimResult minimize_slim(const Mesh& surface, const Eigen::MatrixXd& start, Index pinned, const SmoothingNorm& norm,
                         const SolverOptions& solver, const LocalGlobalOptions& iteration, const SlimObserver& observer) {
  if (start.rows() != surface.vertex_count() || start.cols() != 2)
    throw InvalidArgument("slim: the start must be |V| x 2 (" + std::to_string(surface.vertex_count()) + " x 2), got " +
                          std::to_string(start.rows()) + " x " + std::to_string(start.cols()));
  if (pinned < 0 || pinned >= surface.vertex_count())
    throw InvalidArgument("slim: pinned vertex " + std::to_string(pinned) + " is out of range [0, " +
                          std::to_string(surface.vertex_count()) + ")");
  if (iteration.iterations < 0 && (!(iteration.tolerance >= 0.0) || iteration.max_iterations < 0))
    throw InvalidArgument("slim: the tolerance and max_iterations must be >= 0");
  using Clock = std::chrono::steady_clock;
  SlimResult out;
  auto clock = Clock::now();
  SlimProxyEnergy proxy(surface, start);  // throws for a start that folds
  out.times.assembly += seconds_since(clock);
  // The proxy is positive definite by construction (positive weights, one pinned vertex), but
  // its weights spread as far as its triangles' distortion does (w ~ s^-3/2 for a triangle
  // crushed to s: a uniform Tutte map of a long limb): pivot ratios of 1e-13 are the weights,
  // not a kernel. The singular-pivot test is off for it; a backend that meets a non-positive
  // pivot still fails, and a direction spoilt by round-off is caught by the line search.
  SolverOptions proxy_solver = solver;
  proxy_solver.direct.singular_pivot_ratio = 0.0;
  EnergyMinimizer minimizer(proxy, norm, VertexConstraints::hard({pinned}), proxy_solver);
  if (!minimizer.factorization_status().success) throw SolverError("slim: " + minimizer.factorization_status().message);
  out.times += minimizer.setup_times();
  const Eigen::MatrixXd pin_position = start.row(pinned);

  Eigen::MatrixXd uv = start;
  double energy = proxy.energy(uv);
  out.energy_history = {energy};
  const int cap = iteration.iterations >= 0 ? iteration.iterations : iteration.max_iterations;
  out.stop_reason = "iterations";
  out.converged = iteration.iterations >= 0;
  for (int k = 1; k <= cap; ++k) {
    if (k > 1) {
      clock = Clock::now();
      proxy.reweight(uv);
      out.times.assembly += seconds_since(clock);
      if (!minimizer.refactorize(proxy).success) throw SolverError("slim: " + minimizer.factorization_status().message);
      out.times += minimizer.setup_times();
    }
    const MinimizerResult r = minimizer.solve_with_targets(minimizer.targets(), pin_position, {}, false);
    out.times.solve += r.times.solve;
    if (!r.status.success) throw SolverError("slim: " + r.status.message);
    clock = Clock::now();
    const Eigen::MatrixXd direction = r.positions - uv;
    const double slope = proxy.directional_derivative(uv, direction);
    if (!(slope < 0.0)) {
      out.stop_reason = "no descent";
      out.converged = true;
      out.times.solve += seconds_since(clock);
      break;
    }
    const double step_cap = std::min(1.0, kFlipFreeFraction * max_flip_free_step(surface, uv, direction));
    double step = step_cap;
    double trial_energy = proxy.energy(uv + step * direction);
    int halvings = 0;
    while (!(trial_energy <= energy + kArmijo * step * slope) && halvings < kMaxHalvings) {
      step *= 0.5;
      ++halvings;
      trial_energy = proxy.energy(uv + step * direction);
    }
    out.times.solve += seconds_since(clock);
    if (!(trial_energy <= energy + kArmijo * step * slope)) {
      out.stop_reason = "no descent";
      out.converged = true;
      break;
    }
    uv += step * direction;
    const double previous = energy;
    energy = trial_energy;
    out.energy_history.push_back(energy);
    out.step_lengths.push_back(step);
    out.step_caps.push_back(step_cap);
    out.iterations = k;
    if (iteration.on_step) iteration.on_step(k);
    if (iteration.on_iteration) iteration.on_iteration(k, energy);
    if (observer) observer(k, uv, energy);
    if (iteration.iterations < 0 && std::abs(previous - energy) <= iteration.tolerance * std::abs(energy)) {
      out.stop_reason = "tolerance";
      out.converged = true;
      break;
    }
  }
  record_solver(out, minimizer);
  out.analyses = minimizer.problem().analysis_count();
  out.result.positions = uv;
  out.result.element_energy = proxy.element_energies(uv);
  out.result.energy = out.result.integral_energy = energy;
  out.result.variation_energy = 0.0;
  return out;
}

}  // namespace sqe
