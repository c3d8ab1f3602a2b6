#include "sqe/problem.h"

#include <algorithm>
#include <cmath>

#include "sqe/errors.h"
#include "sqe/piecewise_linear_norm.h"

namespace sqe {

void check_handle_positions(const HandleSet& handles, int d, const std::string& what) {
  if (!has_positions_of(handles, d))
    throw InvalidArgument(what + " need one position of " + std::to_string(d) + " coordinates per vertex");
  if (!handles.positions.allFinite()) throw InvalidArgument(what + " positions contain NaN or Inf");
}

namespace {

/// Throws InvalidArgument unless `positions` is rows x d and finite.
void check_targets(const Eigen::MatrixXd& positions, Index rows, int d, const std::string& what) {
  if (positions.rows() != rows || (rows > 0 && positions.cols() != d))
    throw InvalidArgument(what + " are " + std::to_string(positions.rows()) + " x " + std::to_string(positions.cols()) +
                          ", expected " + std::to_string(rows) + " x " + std::to_string(d));
  if (!positions.allFinite()) throw InvalidArgument(what + " contain NaN or Inf");
}

}  // namespace

Problem::Problem(const Mesh& mesh, EnergyDescription description, const HandleSet& hard, const HandleSet& soft,
                 ProblemOptions options)
    : mesh_(mesh), kind_(description.mesh_kind), options_(std::move(options)), description_(std::move(description)),
      hard_(hard), soft_(soft) {
  const int d = mesh_.dimension();
  check_handle_positions(hard_, d, "hard handles");
  check_handle_positions(soft_, d, "soft handles");
  if (!(options_.soft_weight > 0.0) || !std::isfinite(options_.soft_weight))
    throw InvalidArgument("soft handle weight must be a finite number > 0");
  check_norm_options_for_energy(options_.norm);
  energy_ = make_energy(description_, mesh_, options_.energy_parameters);
}

Problem::~Problem() = default;

void Problem::check_norm_options_for_energy(const SmoothingNormOptions& norm) const {
  check_norm_options(norm);
  if (description_.discretisation == Discretisation::per_vertex && norm.facet_weights.size() != 0)
    throw InvalidArgument(description_.name + ": facet weights are for the per-element W_n, not the per-vertex one");
}

std::unique_ptr<Norm> Problem::make_norm(Discretisation discretisation, const SmoothingNormOptions& options) const {
  if (discretisation == Discretisation::per_vertex)
    return std::make_unique<PiecewiseLinearSmoothingNorm>(
        mesh_, PiecewiseLinearSmoothingNormOptions{options.beta, options.scale_invariant, options.normalization});
  return std::make_unique<SmoothingNorm>(mesh_, options);
}

std::unique_ptr<ExtraRows> Problem::extra_rows(const Energy&) const { return nullptr; }

void Problem::count(const EnergyMinimizer* before, const std::function<const EnergyMinimizer&()>& make) {
  const int analyses = before ? before->problem().analysis_count() : 0;
  const int factorizations = before ? before->factorization_count() : 0;
  const EnergyMinimizer& after = make();
  analyses_ += after.problem().analysis_count() - (&after == before ? analyses : 0);
  factorizations_ += after.factorization_count() - (&after == before ? factorizations : 0);
}

void Problem::build() {
  build_norm();
  build_minimizer();
}

void Problem::build_norm() {
  const auto start = std::chrono::steady_clock::now();
  norm_ = make_norm(description_.discretisation, norm_options_for_build());
  norm_seconds_ = seconds_since(start);
}

void Problem::build_minimizer() {
  extra_ = extra_rows(*energy_);
  count(nullptr, [&]() -> const EnergyMinimizer& {
    minimizer_ = std::make_unique<EnergyMinimizer>(*energy_, *norm_, VertexConstraints::of(hard_, soft_, options_.soft_weight),
                                                   options_.solver, extra_.get());
    return *minimizer_;
  });
}

EnergyMinimizer& Problem::ensure_minimizer() {
  if (!minimizer_) build_minimizer();
  return *minimizer_;
}

void Problem::rebuild_norm() {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<Norm> norm = make_norm(description_.discretisation, norm_options_for_build());
  norm_seconds_ = seconds_since(start);
  if (!minimizer_) {  // not built yet: it will be with this norm
    changed(Change::norm);
    norm_ = std::move(norm);
    return;
  }
  std::unique_ptr<ExtraRows> extra = extra_rows(*energy_);
  if (extra || extra_) {
    // The extra rows' weights depend on the norm options: the system is built again.
    count(nullptr, [&]() -> const EnergyMinimizer& {
      auto minimizer = std::make_unique<EnergyMinimizer>(*energy_, *norm, minimizer_->constraints(), options_.solver,
                                                         extra.get());
      minimizer_ = std::move(minimizer);
      return *minimizer_;
    });
    extra_ = std::move(extra);
  } else {
    count(minimizer_.get(), [&]() -> const EnergyMinimizer& {
      minimizer_->refactorize(*norm);
      return *minimizer_;
    });
  }
  minimizer_solved_ = false;
  changed(Change::norm);  // what else refers to the old norm goes before it
  norm_ = std::move(norm);
}

void Problem::set_beta(double beta) {
  SmoothingNormOptions norm = options_.norm;
  norm.beta = beta;
  set_norm_options(norm);
}

void Problem::set_norm_options(const SmoothingNormOptions& norm) {
  check_norm_options_for_energy(norm);
  const SmoothingNormOptions before = options_.norm;
  options_.norm = norm;
  try {
    rebuild_norm();
  } catch (...) {
    options_.norm = before;
    throw;
  }
}

void Problem::set_hard_targets(const Eigen::MatrixXd& positions) {
  check_targets(positions, static_cast<Index>(hard_.vertices.size()), mesh_.dimension(), "hard handle targets");
  hard_.positions = positions;
  changed(Change::targets);
}

void Problem::set_soft_targets(const Eigen::MatrixXd& positions) {
  check_targets(positions, static_cast<Index>(soft_.vertices.size()), mesh_.dimension(), "soft handle targets");
  soft_.positions = positions;
  changed(Change::targets);
}

void Problem::add_hard_handles(const HandleSet& more) {
  check_handle_positions(more, mesh_.dimension(), "new hard handles");
  const int factorizations = ensure_minimizer().factorization_count();
  minimizer_->add_hard_vertices(more.vertices, options_.edit);
  factorizations_ += minimizer_->factorization_count() - factorizations;
  const Index old = static_cast<Index>(hard_.vertices.size());
  hard_.vertices.insert(hard_.vertices.end(), more.vertices.begin(), more.vertices.end());
  hard_.positions.conservativeResize(old + more.positions.rows(), mesh_.dimension());
  if (more.positions.rows() > 0) hard_.positions.bottomRows(more.positions.rows()) = more.positions;
  changed(Change::handles);
}

void Problem::remove_hard_handles(const std::vector<Index>& vertices) {
  const int factorizations = ensure_minimizer().factorization_count();
  minimizer_->remove_hard_vertices(vertices, options_.edit);
  factorizations_ += minimizer_->factorization_count() - factorizations;
  std::vector<char> removed(mesh_.vertex_count(), 0);
  for (Index v : vertices) removed[v] = 1;
  HandleSet kept;
  kept.positions.resize(static_cast<Index>(hard_.vertices.size() - vertices.size()), mesh_.dimension());
  for (size_t h = 0; h < hard_.vertices.size(); ++h)
    if (!removed[hard_.vertices[h]]) {
      kept.positions.row(static_cast<Index>(kept.vertices.size())) = hard_.positions.row(static_cast<Index>(h));
      kept.vertices.push_back(hard_.vertices[h]);
    }
  hard_ = std::move(kept);
  changed(Change::handles);
}

void Problem::set_start(const Eigen::MatrixXd& start) {
  if (start.size() != 0) check_targets(start, mesh_.vertex_count(), mesh_.dimension(), "start positions");
  start_ = start;
}

void Problem::set_iteration(const LocalGlobalOptions& iteration) { options_.iteration = iteration; }

Eigen::MatrixXd Problem::rest_with_hard_targets() const {
  Eigen::MatrixXd start = mesh_.vertices;
  for (size_t h = 0; h < hard_.vertices.size(); ++h) start.row(hard_.vertices[h]) = hard_.positions.row(static_cast<Index>(h));
  return start;
}

double Problem::handle_residual(const Eigen::MatrixXd& positions) const {
  return std::max(max_handle_residual(positions, hard_), max_handle_residual(positions, soft_));
}

HandleSet Problem::all_handles() const {
  HandleSet all = hard_;
  all.vertices.insert(all.vertices.end(), soft_.vertices.begin(), soft_.vertices.end());
  all.positions.resize(hard_.positions.rows() + soft_.positions.rows(), mesh_.dimension());
  if (hard_.positions.size()) all.positions.topRows(hard_.positions.rows()) = hard_.positions;
  if (soft_.positions.size()) all.positions.bottomRows(soft_.positions.rows()) = soft_.positions;
  return all;
}

Eigen::MatrixXd Problem::default_start(SolveSummary&, const ProgressCallback&) { return rest_with_hard_targets(); }

double Problem::solve_seconds() const { return seconds_since(solve_began_); }

bool Problem::begin_stage(const ProgressCallback& progress, const std::string& stage, int steps) const {
  if (!progress) return true;
  ProblemProgress p;
  p.stage = stage;
  p.steps = steps;
  p.seconds = solve_seconds();
  return progress(p);
}

namespace {

/// A solve the progress callback stopped before any result.
SolveSummary& stopped_before_result(SolveSummary& out, const std::string& stage) {
  out.stopped = true;
  out.converged = false;
  out.result.status.success = false;
  out.result.status.message = stage + ": stopped by the progress callback before a result";
  return out;
}

}  // namespace

SolveSummary Problem::solve_summary(const ProgressCallback& progress) {
  solve_began_ = std::chrono::steady_clock::now();
  SolveSummary out;
  // The set-up's times count once: in the first solve after the system was built.
  const bool with_setup = !minimizer_solved_;
  const std::string name = stage();
  if (!iterates()) {
    if (!begin_stage(progress, name, 0)) return stopped_before_result(out, name);
    ensure_minimizer();
    if (!minimizer_->factorization_status().success)
      throw SolverError(name + ": " + minimizer_->factorization_status().message);
    out.result = minimizer_->solve(hard_.positions, soft_.positions);
    if (!out.result.status.success) throw SolverError(name + ": " + out.result.status.message);
    if (with_setup) out.times += minimizer_->setup_times();
    out.times += out.result.times;
    out.energy_history = {out.result.energy};
    record_solver(out, *minimizer_);
    minimizer_solved_ = true;
    return out;
  }
  Eigen::MatrixXd start = start_;
  if (start.size() == 0) {
    start = default_start(out, progress);
    if (out.stopped || start.size() == 0) return stopped_before_result(out, name);
  }
  LocalGlobalOptions iteration = options_.iteration;
  const std::string global = iteration_stage();
  const int cap = iteration.iterations >= 0 ? iteration.iterations : iteration.max_iterations;
  if (progress) {
    iteration.keep_going = [&, theirs = iteration.keep_going](int step, double objective) {
      ProblemProgress p;
      p.stage = global;
      p.step = step;
      p.steps = cap;
      p.objective = objective;
      p.seconds = solve_seconds();
      const bool go = progress(p);
      return (!theirs || theirs(step, objective)) && go;
    };
  }
  if (!begin_stage(progress, global, cap)) return stopped_before_result(out, global);
  ensure_minimizer();  // after the start: a kind whose start solves a system of its own holds one at a time
  iterate_into(out, *minimizer_, start, hard_.positions, soft_.positions, iteration, global, with_setup);
  minimizer_solved_ = true;
  return out;
}

}  // namespace sqe
