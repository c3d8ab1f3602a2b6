#include "sqe/quadratic_problem.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "sqe/errors.h"
#include "sqe/sparse_products.h"
#include "sqe/topology.h"

namespace sqe {
namespace {

/// A CSC matrix from its arrays.
SparseMatrix from_arrays(Index rows, Index cols, const std::vector<int>& outer, const std::vector<int>& inner,
                         const std::vector<double>& values) {
  SparseMatrix result(rows, cols);
  result.resizeNonZeros(static_cast<Index>(values.size()));
  std::copy(outer.begin(), outer.end(), result.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), result.innerIndexPtr());
  std::copy(values.begin(), values.end(), result.valuePtr());
  return result;
}

/// Columns `columns` of Q (every row, in that order).                 Q.rows() x |columns|
SparseMatrix columns_of(const SparseMatrix& Q, const std::vector<Index>& columns) {
  std::vector<int> outer(1, 0), inner;
  std::vector<double> values;
  for (Index column : columns) {
    for (SparseMatrix::InnerIterator it(Q, column); it; ++it) {
      inner.push_back(static_cast<int>(it.row()));
      values.push_back(it.value());
    }
    outer.push_back(static_cast<int>(inner.size()));
  }
  return from_arrays(Q.rows(), static_cast<Index>(columns.size()), outer, inner, values);
}

}  // namespace

FreeFixedBlocks split_free_fixed(const SparseMatrix& Q, const Constraints& constraints,
                                 const CancellingCouplings* cancelling) {
  const Index n = Q.cols();
  if (Q.rows() != n)
    throw InvalidArgument("split_free_fixed: the matrix is " + std::to_string(Q.rows()) + " x " + std::to_string(n) +
                          ", not square");
  auto check_range = [&](Index u, const char* kind) {
    if (u < 0 || u >= n)
      throw InvalidArgument(std::string("split_free_fixed: ") + kind + " unknown " + std::to_string(u) +
                            " out of range [0, " + std::to_string(n) + ")");
  };
  // position: >= 0 free index, -1 - h for hard constraint h.
  std::vector<Index> position(n, 0);
  for (size_t h = 0; h < constraints.hard.size(); ++h) {
    const Index u = constraints.hard[h];
    check_range(u, "hard");
    if (position[u] < 0) throw InvalidArgument("split_free_fixed: unknown " + std::to_string(u) + " is hard twice");
    position[u] = -1 - static_cast<Index>(h);
  }
  Index free = 0;
  for (Index u = 0; u < n; ++u)
    if (position[u] >= 0) position[u] = free++;
  if (constraints.soft.size() != constraints.soft_weights.size())
    throw InvalidArgument("split_free_fixed: soft unknowns and weights differ in number");
  // The soft weight added to each free diagonal, in the order of Constraints::soft.
  std::vector<double> added(free, 0.0);
  std::vector<char> soft(free, 0);
  for (size_t s = 0; s < constraints.soft.size(); ++s) {
    const Index u = constraints.soft[s];
    check_range(u, "soft");
    if (position[u] < 0) throw InvalidArgument("split_free_fixed: unknown " + std::to_string(u) + " is hard and soft");
    added[position[u]] += constraints.soft_weights[s];
    soft[position[u]] = 1;
  }
  // Q_ff, in parallel over its columns: counted, then written at their offsets. Column c is
  // column `source[c]` of Q without the hard rows and the cancelling couplings, a soft weight
  // added to its diagonal (stored first if Q has none there).
  std::vector<Index> source(static_cast<size_t>(free));
  for (Index col = 0; col < n; ++col)
    if (position[col] >= 0) source[position[col]] = col;
  SparseMatrix compressed;  // the arrays below need Q compressed
  if (!Q.isCompressed()) {
    compressed = Q;
    compressed.makeCompressed();
  }
  const SparseMatrix& packed = Q.isCompressed() ? Q : compressed;
  const int* q_outer = packed.outerIndexPtr();
  const int* q_inner = packed.innerIndexPtr();
  const double* q_values = packed.valuePtr();
  auto kept = [&](Index row, Index col) {
    return position[row] >= 0 && !(cancelling && row != col && cancelling->cancels(row, col));
  };
  std::vector<int> outer(static_cast<size_t>(free) + 1, 0);
  std::vector<char> keep(static_cast<size_t>(packed.nonZeros()), 0);  // per entry of Q: in Q_ff
  tbb::parallel_for(tbb::blocked_range<Index>(0, free, 2048), [&](const tbb::blocked_range<Index>& range) {
    for (Index c = range.begin(); c != range.end(); ++c) {
      const Index col = source[c];
      int count = 0;
      bool has_diagonal = false;
      for (int q = q_outer[col]; q < q_outer[col + 1]; ++q)
        if (kept(q_inner[q], col)) {
          keep[q] = 1;
          ++count;
          has_diagonal |= q_inner[q] == col;
        }
      outer[c + 1] = count + (soft[c] && !has_diagonal ? 1 : 0);
    }
  });
  for (Index c = 0; c < free; ++c) outer[c + 1] += outer[c];
  SparseMatrix free_free(free, free);
  free_free.resizeNonZeros(outer[free]);
  std::copy(outer.begin(), outer.end(), free_free.outerIndexPtr());
  int* ff_inner = free_free.innerIndexPtr();
  double* ff_values = free_free.valuePtr();
  tbb::parallel_for(tbb::blocked_range<Index>(0, free, 2048), [&](const tbb::blocked_range<Index>& range) {
    for (Index c = range.begin(); c != range.end(); ++c) {
      const Index col = source[c];
      int next = outer[c];
      bool diagonal_pending = soft[c];
      for (int q = q_outer[col]; q < q_outer[col + 1]; ++q) {
        if (!keep[q]) continue;
        const Index r = position[q_inner[q]];
        double value = q_values[q];
        if (diagonal_pending && r >= c) {
          diagonal_pending = false;
          if (r == c) {
            value += added[c];
          } else {  // no stored diagonal: the soft weight alone, before the rows below it
            ff_inner[next] = static_cast<int>(c);
            ff_values[next++] = added[c];
          }
        }
        ff_inner[next] = static_cast<int>(r);
        ff_values[next++] = value;
      }
      if (diagonal_pending) {
        ff_inner[next] = static_cast<int>(c);
        ff_values[next++] = added[c];
      }
    }
  });
  FreeFixedBlocks blocks;
  blocks.free_free = std::move(free_free);
  std::vector<int> inner;
  std::vector<double> values;
  // Q_fc: column h is the free rows of column hard[h].
  const Index hard = static_cast<Index>(constraints.hard.size());
  outer.assign(hard + 1, 0);
  inner.clear();
  values.clear();
  for (Index h = 0; h < hard; ++h) {
    for (SparseMatrix::InnerIterator it(Q, constraints.hard[h]); it; ++it)
      if (kept(it.row(), constraints.hard[h])) {
        inner.push_back(static_cast<int>(position[it.row()]));
        values.push_back(it.value());
      }
    outer[h + 1] = static_cast<int>(inner.size());
  }
  blocks.free_fixed = from_arrays(free, hard, outer, inner, values);
  return blocks;
}

QuadraticProblem::QuadraticProblem(const RowMatrix& E, const Norm& norm, const Constraints& constraints,
                                   const SolverOptions& solver_options)
    : QuadraticProblem(E, norm, constraints, make_linear_solver(solver_options)) {}

QuadraticProblem::QuadraticProblem(const RowMatrix& E, const Norm& norm, const Constraints& constraints,
                                   std::unique_ptr<LinearSolver> solver,
                                   std::shared_ptr<const CancellingCouplings> cancelling)
    : E_(E),
      norm_(&norm),
      unknowns_(E.cols()),
      constraints_(constraints),
      solver_(std::move(solver)),
      cancelling_(std::move(cancelling)) {
  if (!solver_) throw InvalidArgument("QuadraticProblem: no solver (null)");
  norm.components_of(E.rows());
  if (constraints.soft.size() != constraints.soft_weights.size())
    throw InvalidArgument("soft constraints: " + std::to_string(constraints.soft.size()) + " unknowns but " +
                          std::to_string(constraints.soft_weights.size()) + " weights");
  // position_: >= 0 free index, -1 - h for hard constraint h.
  position_.assign(unknowns_, 0);
  std::vector<int> soft_seen(unknowns_, 0);
  auto check_range = [&](Index u, const char* kind) {
    if (u < 0 || u >= unknowns_)
      throw InvalidArgument(std::string(kind) + " constraint on unknown " + std::to_string(u) + ", out of range [0, " +
                            std::to_string(unknowns_) + ")");
  };
  for (size_t h = 0; h < constraints.hard.size(); ++h) {
    const Index u = constraints.hard[h];
    check_range(u, "hard");
    if (position_[u] < 0)
      throw InvalidArgument("unknown " + std::to_string(u) + " has two hard constraints (entries " +
                            std::to_string(-1 - position_[u]) + " and " + std::to_string(h) + ")");
    position_[u] = -1 - static_cast<Index>(h);
  }
  for (size_t s = 0; s < constraints.soft.size(); ++s) {
    const Index u = constraints.soft[s];
    check_range(u, "soft");
    if (position_[u] < 0)
      throw InvalidArgument("conflicting constraints: unknown " + std::to_string(u) + " is both hard and soft");
    if (soft_seen[u]++)
      throw InvalidArgument("unknown " + std::to_string(u) + " has two soft constraints");
    if (!(constraints.soft_weights[s] > 0.0) || !std::isfinite(constraints.soft_weights[s]))
      throw InvalidArgument("soft constraint " + std::to_string(s) + " needs a finite weight > 0");
  }
  for (Index u = 0; u < unknowns_; ++u)
    if (position_[u] >= 0) {
      position_[u] = static_cast<Index>(free_.size());
      free_.push_back(u);
    }
  if (free_.empty()) throw InvalidArgument("every unknown is fixed by a hard constraint: nothing to solve");
  if (const MeshPart* part = norm.distributed_part()) {
    if (!solver_->sum_over_processes())
      throw InvalidArgument("solver '" + solver_->name() + "' cannot solve a system assembled in parts on " +
                            std::to_string(part->size) + " processes (use a distributed one: petsc)");
    adds_soft_terms_ = part->rank == 0;  // counted once in the sum
  }

  form_and_factorize();
}

void QuadraticProblem::prepare_repeated_solves() const {
  solver_->prepare_repeated_solves();
  // With beta > 0, E^T W_n holds the rows of the neighbours too (4x E's entries): no gain.
  if (!norm_->integrates_by_measure() || E_.rows() == 0) return;
  {
    std::lock_guard<std::mutex> lock(rhs_operator_->mutex);
    if (rhs_operator_->matrix) return;
  }
  // N is diagonal here: its weights are N 1. Row f of the operator is column free_[f] of E, each
  // entry times the weight of its row.
  const Eigen::VectorXd weight = norm_->apply(Eigen::MatrixXd::Ones(E_.rows(), 1)).col(0);
  const SparseMatrix columns = E_;  // column j: the rows of E at unknown j, increasing
  auto K = std::make_shared<RowMatrix>(static_cast<Index>(free_.size()), E_.rows());
  Index entries = 0;
  for (Index u : free_) entries += columns.outerIndexPtr()[u + 1] - columns.outerIndexPtr()[u];
  K->resizeNonZeros(entries);
  int* outer = K->outerIndexPtr();
  outer[0] = 0;
  for (size_t f = 0; f < free_.size(); ++f) {
    const Index u = free_[f];
    int q = outer[f];
    for (SparseMatrix::InnerIterator it(columns, u); it; ++it, ++q) {
      K->innerIndexPtr()[q] = static_cast<int>(it.row());
      K->valuePtr()[q] = it.value() * weight(it.row());
    }
    outer[f + 1] = q;
  }
  std::lock_guard<std::mutex> lock(rhs_operator_->mutex);
  if (!rhs_operator_->matrix) rhs_operator_->matrix = std::move(K);
}

void QuadraticProblem::form_and_factorize() {
  {
    std::lock_guard<std::mutex> lock(rhs_operator_->mutex);
    rhs_operator_->matrix.reset();  // E or the norm changes: made again by the next prepare
  }
  SparseMatrix& normal = normal_->matrix;
  if (formed_) {
    norm_->update_normal_matrix(E_, normal, normal_cache_);
  } else {
    // The refill plan of E^T N E is about as large as E^T N E itself
    // and only a refactorize uses it: the first formation keeps none (it is gone before the
    // factorisation, the memory peak), the first refactorize keeps one for the next.
    std::unique_ptr<NormalMatrixCache> none;
    norm_->update_normal_matrix(E_, normal, none);
    formed_ = true;
  }
  normal_->held = true;
  // Entries that cancel analytically hold round-off only: left out, they are the structural
  // zeros they are (LSCM at beta = 0, planar ASAP at every beta: half of the stored entries,
  // not filled by the factor).
  leaves_out_cancelling_ = cancelling_ && (norm_->integrates_by_measure() ||
                                           (cancelling_->cancel_in_facet_jumps() &&
                                            norm_->integrates_by_measure_and_facet_jumps()));
  Constraints without_soft;
  if (!adds_soft_terms_) without_soft.hard = constraints_.hard;
  FreeFixedBlocks blocks = split_free_fixed(normal, adds_soft_terms_ ? constraints_ : without_soft,
                                            leaves_out_cancelling_ ? cancelling_.get() : nullptr);
  free_fixed_ = std::move(blocks.free_fixed);
  hard_columns_ = columns_of(normal, constraints_.hard);
  // Without a refill plan nothing here reads E^T N E again: freed before the factorisation.
  if (!normal_cache_) {
    SparseMatrix().swap(normal);  // (assigning an empty matrix would keep the storage)
    normal_->held = false;
  }
  const SparseMatrix& free_free = blocks.free_free;
  const int* outer = free_free.outerIndexPtr();
  const int* inner = free_free.innerIndexPtr();
  const bool same_pattern = !analysed_outer_.empty() &&
                            std::equal(analysed_outer_.begin(), analysed_outer_.end(), outer, outer + free_free.cols() + 1) &&
                            std::equal(analysed_inner_.begin(), analysed_inner_.end(), inner, inner + free_free.nonZeros());
  if (!same_pattern) {
    analysed_outer_.assign(outer, outer + free_free.cols() + 1);
    analysed_inner_.assign(inner, inner + free_free.nonZeros());
    factorization_status_ = solver_->analyze(free_free);
    if (!factorization_status_.success) {
      analysed_outer_.clear();  // analyse again next time
      return;
    }
  }
  factorization_status_ = solver_->factorize(free_free);
}

const SparseMatrix& QuadraticProblem::normal_matrix() const {
  std::lock_guard<std::mutex> lock(normal_->mutex);
  if (!normal_->held) {
    // Isolated: while the formation's parallel loops wait, this thread (holding the lock) must
    // not pick up a task of the caller's that could call normal_matrix() again.
    tbb::this_task_arena::isolate([&] {
      std::unique_ptr<NormalMatrixCache> none;  // as the first formation
      norm_->update_normal_matrix(E_, normal_->matrix, none);
    });
    normal_->held = true;
  }
  return normal_->matrix;
}

const SolverStatus& QuadraticProblem::refactorize() {
  if (E_.cols() != unknowns_)
    throw InvalidArgument("refactorize: E now has " + std::to_string(E_.cols()) + " columns, the problem " +
                          std::to_string(unknowns_) + " unknowns");
  norm_->components_of(E_.rows());
  form_and_factorize();
  return factorization_status_;
}

const SolverStatus& QuadraticProblem::refactorize(const Norm& norm) {
  if (norm.sites() != norm_->sites())  // checked before anything changes
    throw InvalidArgument("refactorize: the new norm has " + std::to_string(norm.sites()) + " sites, the problem's " +
                          std::to_string(norm_->sites()));
  norm.components_of(E_.rows());
  if (&norm != norm_) normal_cache_.reset();  // the cache belongs to the norm that made it
  norm_ = &norm;
  return refactorize();
}

QuadraticProblem::~QuadraticProblem() = default;
QuadraticProblem::QuadraticProblem(QuadraticProblem&&) noexcept = default;

SolveResult QuadraticProblem::solve(const Eigen::MatrixXd& c, const Eigen::MatrixXd& hard_values,
                                    const Eigen::MatrixXd& soft_targets, const Eigen::MatrixXd& initial_guess) const {
  const Index m = c.cols();
  auto shape = [](const Eigen::MatrixXd& x) { return std::to_string(x.rows()) + " x " + std::to_string(x.cols()); };
  if (c.rows() != E_.rows())
    throw InvalidArgument("targets c are " + shape(c) + ", expected " + std::to_string(E_.rows()) + " rows");
  if (hard_values.rows() != static_cast<Index>(constraints_.hard.size()) || (hard_values.size() && hard_values.cols() != m))
    throw InvalidArgument("hard values are " + shape(hard_values) + ", expected " +
                          std::to_string(constraints_.hard.size()) + " x " + std::to_string(m));
  const bool soft = !constraints_.soft.empty();
  if (soft && (soft_targets.rows() != static_cast<Index>(constraints_.soft.size()) || soft_targets.cols() != m))
    throw InvalidArgument("soft targets are " + shape(soft_targets) + ", expected " +
                          std::to_string(constraints_.soft.size()) + " x " + std::to_string(m));
  if (!c.allFinite()) throw InvalidArgument("targets c contain NaN or Inf");
  if (!hard_values.allFinite()) throw InvalidArgument("hard constraint values contain NaN or Inf");
  if (soft && !soft_targets.allFinite()) throw InvalidArgument("soft constraint targets contain NaN or Inf");
  if (initial_guess.size() && (initial_guess.rows() != unknowns_ || initial_guess.cols() != m))
    throw InvalidArgument("initial guess is " + shape(initial_guess) + ", expected " + std::to_string(unknowns_) + " x " +
                          std::to_string(m));
  if (!initial_guess.allFinite()) throw InvalidArgument("initial guess contains NaN or Inf");

  SolveResult result;
  if (!factorization_status_.success) {
    result.status = factorization_status_;
    return result;
  }
  std::shared_ptr<const RowMatrix> rhs_operator;
  {
    std::lock_guard<std::mutex> lock(rhs_operator_->mutex);
    rhs_operator = rhs_operator_->matrix;
  }
  Eigen::MatrixXd rhs;
  if (rhs_operator) {
    rhs = times(*rhs_operator, c);  // (E^T N)_free c
  } else {
    const Eigen::MatrixXd full_rhs = transpose_times(E_, norm_->apply(c));  // E^T N c
    rhs.resize(static_cast<Index>(free_.size()), m);
    for (size_t f = 0; f < free_.size(); ++f) rhs.row(static_cast<Index>(f)) = full_rhs.row(free_[f]);
  }
  const Eigen::MatrixXd fixed = hard_values.size() ? hard_values : Eigen::MatrixXd::Zero(0, m);
  if (fixed.rows() > 0) rhs -= free_fixed_ * fixed;
  for (size_t s = 0; adds_soft_terms_ && s < constraints_.soft.size(); ++s)
    rhs.row(position_[constraints_.soft[s]]) += constraints_.soft_weights[s] * soft_targets.row(static_cast<Index>(s));

  // The guess's free rows; an empty matrix tells the solver to start from zero.
  Eigen::MatrixXd free_solution;
  if (initial_guess.size()) {
    free_solution.resize(rhs.rows(), m);
    for (size_t f = 0; f < free_.size(); ++f) free_solution.row(static_cast<Index>(f)) = initial_guess.row(free_[f]);
  }
  result.status = solver_->solve(rhs, free_solution);
  if (!result.status.success) return result;
  result.solution.resize(unknowns_, m);
  for (size_t f = 0; f < free_.size(); ++f) result.solution.row(free_[f]) = free_solution.row(static_cast<Index>(f));
  for (size_t h = 0; h < constraints_.hard.size(); ++h) result.solution.row(constraints_.hard[h]) = fixed.row(static_cast<Index>(h));
  return result;
}

namespace {

/// check_components_constrained on components computed already.
void check_constrained_counts(const Mesh& mesh, const Components& components,
                              const std::vector<Index>& constrained_vertices, int needed) {
  std::vector<int> count(components.count, 0);
  std::vector<bool> marked(mesh.vertex_count(), false);
  for (Index v : constrained_vertices) {
    if (v < 0 || v >= mesh.vertex_count())
      throw InvalidArgument("constrained vertex " + std::to_string(v) + " out of range [0, " +
                            std::to_string(mesh.vertex_count()) + ")");
    if (!marked[v]) {
      marked[v] = true;
      ++count[components.vertex_component(v)];
    }
  }
  std::vector<Index> size(components.count, 0), example(components.count, -1);
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    const Index c = components.vertex_component(v);
    ++size[c];
    if (example[c] < 0) example[c] = v;
  }
  Index floating = 0, first = -1;
  for (Index c = 0; c < components.count; ++c)
    if (count[c] < needed) {
      if (first < 0) first = c;
      ++floating;
    }
  if (floating == 0) return;
  std::ostringstream msg;
  msg << floating << " of " << components.count << " connected components "
      << (floating == 1 ? "is" : "are") << " left floating by the constraints: component " << first << " ("
      << size[first] << " vertices, e.g. vertex " << example[first] << ") has " << count[first]
      << " constrained vertices, the energy needs " << needed;
  if (components.count > mesh.element_count() / 2)
    msg << " (the mesh looks like an unwelded triangle soup: weld duplicated vertices first)";
  throw InvalidArgument(msg.str());
}

}  // namespace

void check_components_constrained(const Mesh& mesh, const std::vector<Index>& constrained_vertices, int needed) {
  check_constrained_counts(mesh, connected_components(mesh), constrained_vertices, needed);
}

void check_constraints_fix_kernel(const Mesh& mesh, const std::vector<Index>& constrained_vertices, int needed) {
  const Components components = connected_components(mesh);  // once, for both checks
  check_constrained_counts(mesh, components, constrained_vertices, needed);
  // A kernel that needs k vertices (translations: 1; similarities or infinitesimal rotations in
  // the plane: 2; rigid motions in space: 3) is fixed only by vertices whose rest positions span
  // an affine space of dimension k - 1: two coincident or three collinear handles are not enough.
  const int dimension = std::min(needed - 1, mesh.dimension());
  if (dimension < 1) return;
  std::vector<std::vector<Index>> by_component(components.count);
  std::vector<bool> marked(mesh.vertex_count(), false);
  for (Index v : constrained_vertices)
    if (!marked[v]) {
      marked[v] = true;
      by_component[components.vertex_component(v)].push_back(v);
    }
  const double tolerance = 1e-9 * std::max(bounding_box_diagonal(mesh.vertices), 1e-300);
  for (Index c = 0; c < components.count; ++c) {
    const auto& vertices = by_component[c];
    Eigen::MatrixXd spread(mesh.dimension(), vertices.size() - 1);
    for (size_t i = 1; i < vertices.size(); ++i)
      spread.col(static_cast<Index>(i - 1)) = (mesh.vertices.row(vertices[i]) - mesh.vertices.row(vertices[0])).transpose();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(spread);
    int rank = 0;
    for (Index i = 0; i < svd.singularValues().size(); ++i) rank += svd.singularValues()(i) > tolerance;
    if (rank >= dimension) continue;
    throw InvalidArgument("the " + std::to_string(vertices.size()) + " constrained vertices of component " +
                          std::to_string(c) + " (e.g. vertex " + std::to_string(vertices[0]) + ") are " +
                          (rank == 0 ? "at one rest position" : "collinear in the rest pose") +
                          ": they do not fix the energy's kernel, which needs " + std::to_string(needed) +
                          (dimension == 1 ? " distinct" : " non-collinear") + " constrained vertices");
  }
}

}  // namespace sqe
