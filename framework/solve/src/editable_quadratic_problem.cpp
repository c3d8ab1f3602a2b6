#include "sqe/editable_quadratic_problem.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <string>

#include "sqe/errors.h"

namespace sqe {
namespace {

std::string shape(const Eigen::MatrixXd& x) { return std::to_string(x.rows()) + " x " + std::to_string(x.cols()); }

/// "unknowns 3, 7 and 9" for a message (at most 5 listed).
std::string unknown_list(const std::vector<Index>& unknowns) {
  std::string s = unknowns.size() == 1 ? "unknown " : "unknowns ";
  for (size_t i = 0; i < unknowns.size() && i < 5; ++i) {
    if (i) s += i + 1 == unknowns.size() ? " and " : ", ";
    s += std::to_string(unknowns[i]);
  }
  if (unknowns.size() > 5) s += ", ... (" + std::to_string(unknowns.size()) + " in all)";
  return s;
}

}  // namespace

void EditableQuadraticProblem::check_options(const EditOptions& edit) {
  if (edit.max_extra_unknowns < 0)
    throw InvalidArgument("edit options: max_extra_unknowns must be >= 0, got " + std::to_string(edit.max_extra_unknowns));
  if (edit.kept_columns_budget < 0)
    throw InvalidArgument("edit options: kept_columns_budget must be >= 0, got " +
                          std::to_string(edit.kept_columns_budget));
  if (!(edit.singular_tolerance > 0.0 && edit.singular_tolerance < 1.0))
    throw InvalidArgument("edit options: singular_tolerance must be in (0, 1), got " +
                          std::to_string(edit.singular_tolerance));
}

EditableQuadraticProblem::EditableQuadraticProblem(const RowMatrix& E, const Norm& norm, const Constraints& constraints,
                                                   const SolverOptions& solver, const EditOptions& edit)
    : E_(E), norm_(&norm), solver_options_(solver), options_(edit) {
  check_options(edit);
  base_ = std::make_unique<QuadraticProblem>(E, norm, constraints, solver);
  soft_.assign(base_->unknowns(), 0);
  for (Index u : constraints.soft) soft_[u] = 1;
  rebuild_positions();
  hard_ = constraints.hard;
}

EditableQuadraticProblem::EditableQuadraticProblem(std::unique_ptr<QuadraticProblem> base, const RowMatrix& E,
                                                   const Norm& norm, const SolverOptions& solver, const EditOptions& edit)
    : E_(E), norm_(&norm), solver_options_(solver), options_(edit), base_(std::move(base)) {
  check_options(edit);
  if (!base_) throw InvalidArgument("edit session: no problem to adopt");
  soft_.assign(base_->unknowns(), 0);
  for (Index u : base_->constraints().soft) soft_[u] = 1;
  rebuild_positions();
  hard_ = base_->constraints().hard;
}

EditableQuadraticProblem::~EditableQuadraticProblem() = default;
EditableQuadraticProblem::EditableQuadraticProblem(EditableQuadraticProblem&&) noexcept = default;

void EditableQuadraticProblem::rebuild_positions() {
  const Index n = base_->unknowns();
  base_hard_position_.assign(n, -1);
  base_free_position_.assign(n, -1);
  const std::vector<Index>& base_hard = base_->constraints().hard;
  for (size_t h = 0; h < base_hard.size(); ++h) base_hard_position_[base_hard[h]] = static_cast<Index>(h);
  const std::vector<Index>& free = base_->free_unknowns();
  for (size_t f = 0; f < free.size(); ++f) base_free_position_[free[f]] = static_cast<Index>(f);
  clear_extras();
}

Constraints EditableQuadraticProblem::constraints() const {
  Constraints c = base_->constraints();
  c.hard = hard_;
  return c;
}

void EditableQuadraticProblem::add_hard(const std::vector<Index>& list) {
  const Index n = unknowns();
  std::vector<char> hard(n, 0);
  for (Index u : hard_) hard[u] = 1;
  std::vector<Index> next = hard_;
  for (Index u : list) {
    if (u < 0 || u >= n)
      throw InvalidArgument("add_hard: unknown " + std::to_string(u) + " out of range [0, " + std::to_string(n) + ")");
    if (hard[u] == 1) throw InvalidArgument("add_hard: unknown " + std::to_string(u) + " is hard already");
    if (hard[u] == 2) throw InvalidArgument("add_hard: unknown " + std::to_string(u) + " is listed twice");
    if (soft_[u])
      throw InvalidArgument("add_hard: conflicting constraints: unknown " + std::to_string(u) +
                            " has a soft constraint");
    hard[u] = 2;
    next.push_back(u);
  }
  if (static_cast<Index>(next.size()) >= n)
    throw InvalidArgument("add_hard: every unknown would be fixed by a hard constraint: nothing to solve");
  try {
    apply(next);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("add_hard: adding " + unknown_list(list) + " " + e.what());
  }
}

void EditableQuadraticProblem::remove_hard(const std::vector<Index>& list) {
  const Index n = unknowns();
  std::vector<char> mark(n, 0);  // 1 hard, 2 hard and being removed
  for (Index u : hard_) mark[u] = 1;
  for (Index u : list) {
    if (u < 0 || u >= n)
      throw InvalidArgument("remove_hard: unknown " + std::to_string(u) + " out of range [0, " + std::to_string(n) + ")");
    if (mark[u] == 0) throw InvalidArgument("remove_hard: unknown " + std::to_string(u) + " is not hard");
    if (mark[u] == 2) throw InvalidArgument("remove_hard: unknown " + std::to_string(u) + " is listed twice");
    mark[u] = 2;
  }
  std::vector<Index> next;
  next.reserve(hard_.size());
  for (Index u : hard_)
    if (mark[u] == 1) next.push_back(u);
  try {
    apply(next);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("remove_hard: removing " + unknown_list(list) + " " + e.what());
  }
}

const SolverStatus& EditableQuadraticProblem::refactorize_for_edits() {
  rebuild_base(hard_);
  return factorization_status();
}

void EditableQuadraticProblem::apply(const std::vector<Index>& next) {
  // The extra unknowns `next` would have against the kept factorisation.
  Index extra = 0;
  std::vector<char> hard(unknowns(), 0);
  for (Index u : next) {
    hard[u] = 1;
    extra += base_hard_position_[u] < 0;
  }
  for (Index u : base_->constraints().hard) extra += !hard[u];
  if (!base_->factorization_status().success || extra > options_.max_extra_unknowns)
    rebuild_base(next);
  else
    update(next);
  hard_ = next;
}

const SolverStatus& EditableQuadraticProblem::refactorize() {
  if (extra_.empty()) {
    base_->refactorize();
    rebuild_positions();
  } else {
    Constraints c = base_->constraints();
    c.hard = hard_;
    factorizations_before_ += base_->factorization_count();
    base_ = std::make_unique<QuadraticProblem>(E_, *norm_, c, solver_options_);
    rebuild_positions();
  }
  return base_->factorization_status();
}

const SolverStatus& EditableQuadraticProblem::refactorize(const Norm& norm) {
  if (extra_.empty()) {
    base_->refactorize(norm);
    norm_ = &norm;
    rebuild_positions();
    return base_->factorization_status();
  }
  norm_ = &norm;
  return refactorize();
}

void EditableQuadraticProblem::rebuild_base(const std::vector<Index>& hard) {
  Constraints c = base_->constraints();
  c.hard = hard;
  auto problem = std::make_unique<QuadraticProblem>(E_, *norm_, c, solver_options_);
  if (!problem->factorization_status().success && base_->factorization_status().success)
    throw InvalidArgument("leaves the system singular (refactorised: " + problem->factorization_status().message +
                          "): the constraints left do not fix the energy's kernel");
  factorizations_before_ += base_->factorization_count();
  base_ = std::move(problem);
  rebuild_positions();
}

Eigen::VectorXd EditableQuadraticProblem::border_column(const Extra& extra) const {
  Eigen::VectorXd column = Eigen::VectorXd::Zero(static_cast<Index>(base_->free_unknowns().size()));
  if (extra.released) {
    for (SparseMatrix::InnerIterator it(base_->free_fixed_block(), extra.base_index); it; ++it) column(it.row()) = it.value();
  } else {
    column(extra.base_index) = 1.0;
  }
  return column;
}

double EditableQuadraticProblem::border_dot(const Extra& extra, const Eigen::Ref<const Eigen::VectorXd>& z) const {
  if (!extra.released) return z(extra.base_index);
  double sum = 0.0;
  for (SparseMatrix::InnerIterator it(base_->free_fixed_block(), extra.base_index); it; ++it) sum += it.value() * z(it.row());
  return sum;
}

void EditableQuadraticProblem::update(const std::vector<Index>& next) {
  const Index n = unknowns();
  const Index free = static_cast<Index>(base_->free_unknowns().size());
  std::vector<char> hard(n, 0), extra_now(n, 0);
  for (Index u : next) hard[u] = 1;
  // The extras that stay (in their order), then the new ones: released in base order, added in
  // the order of `next`.
  std::vector<Extra> extras;
  std::vector<Index> old_index;
  for (size_t i = 0; i < extra_.size(); ++i) {
    const Extra& e = extra_[i];
    if (e.released == !hard[e.unknown]) {
      extras.push_back(e);
      old_index.push_back(static_cast<Index>(i));
      extra_now[e.unknown] = 1;
    }
  }
  const Index kept_old = static_cast<Index>(extras.size());
  const std::vector<Index>& base_hard = base_->constraints().hard;
  for (size_t h = 0; h < base_hard.size(); ++h)
    if (!hard[base_hard[h]] && !extra_now[base_hard[h]]) extras.push_back({base_hard[h], true, static_cast<Index>(h)});
  for (Index u : next)
    if (base_hard_position_[u] < 0 && !extra_now[u]) extras.push_back({u, false, base_free_position_[u]});
  const Index p = static_cast<Index>(extras.size());
  if (p == 0) {
    clear_extras();
    return;
  }

  Eigen::MatrixXd S(p, p);
  for (Index a = 0; a < kept_old; ++a)
    for (Index b = 0; b < kept_old; ++b) S(a, b) = schur_(old_index[a], old_index[b]);
  const bool keep = (kept_ || kept_old == 0) && free * p <= options_.kept_columns_budget;
  Eigen::MatrixXd Z;
  if (keep) {
    Z.resize(free, p);
    for (Index a = 0; a < kept_old; ++a) Z.col(a) = solved_columns_.col(old_index[a]);
  }
  // Z's new columns, a block of right-hand sides at a time (at most 4M doubles per block).
  const Index block = std::clamp<Index>((Index(1) << 22) / std::max<Index>(free, 1), 1, 64);
  const SparseMatrix& Q = base_->hard_columns();  // Q(:, h) for the base's hard h
  for (Index start = kept_old; start < p; start += block) {
    const Index cols = std::min(block, p - start);
    Eigen::MatrixXd M(free, cols), solved;
    for (Index j = 0; j < cols; ++j) M.col(j) = border_column(extras[start + j]);
    const SolverStatus status = base_->solver().solve(M, solved);
    if (!status.success) throw SolverError("edit: a back-substitution with the kept factorisation failed: " + status.message);
    for (Index j = 0; j < cols; ++j) {
      const Index b = start + j;
      for (Index a = 0; a <= b; ++a) {
        double value = -border_dot(extras[a], solved.col(j));
        if (extras[a].released && extras[b].released) value += Q.coeff(extras[a].unknown, extras[b].base_index);
        S(a, b) = S(b, a) = value;
      }
    }
    if (keep) Z.middleCols(start, cols) = solved;
  }
  edit_solves_ += p - kept_old;

  // Scaled to unit diagonal blocks: released by sqrt(Q_hh), added by sqrt((K^{-1})_uu) = sqrt(-S_uu).
  Eigen::VectorXd scale(p);
  Index released = 0;
  for (Index a = 0; a < p; ++a) {
    const double d = extras[a].released ? Q.coeff(extras[a].unknown, extras[a].base_index) : -S(a, a);
    scale(a) = d > 0.0 ? std::sqrt(d) : 1.0;
    released += extras[a].released;
  }
  const Eigen::MatrixXd scaled = scale.asDiagonal().inverse() * S * scale.asDiagonal().inverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
  const Eigen::VectorXd& values = eigen.eigenvalues();
  // The scaled released block is at most I and the added block has unit diagonal, so a stiff
  // direction has an eigenvalue of order 1: the tolerance is (nearly) absolute.
  const double threshold = options_.singular_tolerance * std::max(1.0, values.cwiseAbs().maxCoeff());
  Index positive = 0, negative = 0;
  for (Index a = 0; a < p; ++a) {
    positive += values(a) > threshold;
    negative += values(a) < -threshold;
  }
  if (eigen.info() != Eigen::Success || !values.allFinite() || positive != released || negative != p - released)
    throw InvalidArgument("leaves the system singular (" + std::to_string(p - positive - negative) +
                          " direction(s) without stiffness): the constraints left do not fix the energy's kernel");

  extra_ = std::move(extras);
  schur_ = std::move(S);
  schur_vectors_ = eigen.eigenvectors();
  schur_values_ = values;
  schur_scale_ = std::move(scale);
  solved_columns_ = std::move(Z);
  kept_ = keep;
}

void EditableQuadraticProblem::clear_extras() {
  extra_.clear();
  schur_.resize(0, 0);
  schur_vectors_.resize(0, 0);
  schur_values_.resize(0);
  schur_scale_.resize(0);
  solved_columns_.resize(0, 0);
  kept_ = true;
}

SolveResult EditableQuadraticProblem::solve(const Eigen::MatrixXd& c, const Eigen::MatrixXd& hard_values,
                                            const Eigen::MatrixXd& soft_targets,
                                            const Eigen::MatrixXd& initial_guess) const {
  const Index m = c.cols(), n = unknowns();
  const Constraints& base = base_->constraints();
  if (c.rows() != E_.rows())
    throw InvalidArgument("targets c are " + shape(c) + ", expected " + std::to_string(E_.rows()) + " rows");
  if (hard_values.rows() != static_cast<Index>(hard_.size()) || (hard_values.size() && hard_values.cols() != m))
    throw InvalidArgument("hard values are " + shape(hard_values) + ", expected " + std::to_string(hard_.size()) +
                          " x " + std::to_string(m) + " (in the order of hard())");
  const bool soft = !base.soft.empty();
  if (soft && (soft_targets.rows() != static_cast<Index>(base.soft.size()) || soft_targets.cols() != m))
    throw InvalidArgument("soft targets are " + shape(soft_targets) + ", expected " + std::to_string(base.soft.size()) +
                          " x " + std::to_string(m));
  if (!c.allFinite()) throw InvalidArgument("targets c contain NaN or Inf");
  if (!hard_values.allFinite()) throw InvalidArgument("hard constraint values contain NaN or Inf");
  if (soft && !soft_targets.allFinite()) throw InvalidArgument("soft constraint targets contain NaN or Inf");
  if (initial_guess.size() && (initial_guess.rows() != n || initial_guess.cols() != m))
    throw InvalidArgument("initial guess is " + shape(initial_guess) + ", expected " + std::to_string(n) + " x " +
                          std::to_string(m));
  if (!initial_guess.allFinite()) throw InvalidArgument("initial guess contains NaN or Inf");

  SolveResult result;
  if (!base_->factorization_status().success) {
    result.status = base_->factorization_status();
    return result;
  }
  const std::vector<Index>& free = base_->free_unknowns();
  const Index nf = static_cast<Index>(free.size());
  // Values of the base's hard unknowns (0 for the released ones, which are unknowns now), then
  // f = (E^T N c)_F0 - Q_fc v + soft terms: the base problem's right-hand side.
  Eigen::MatrixXd fixed = Eigen::MatrixXd::Zero(static_cast<Index>(base.hard.size()), m);
  for (size_t k = 0; k < hard_.size(); ++k)
    if (base_hard_position_[hard_[k]] >= 0) fixed.row(base_hard_position_[hard_[k]]) = hard_values.row(static_cast<Index>(k));
  const Eigen::MatrixXd full_rhs = E_.transpose() * norm_->apply(c);  // E^T N c
  Eigen::MatrixXd f(nf, m);
  for (Index r = 0; r < nf; ++r) f.row(r) = full_rhs.row(free[r]);
  if (fixed.rows() > 0) f -= base_->free_fixed_block() * fixed;
  for (size_t s = 0; s < base.soft.size(); ++s)
    f.row(base_free_position_[base.soft[s]]) += base.soft_weights[s] * soft_targets.row(static_cast<Index>(s));

  Eigen::MatrixXd w;
  if (initial_guess.size()) {
    w.resize(nf, m);
    for (Index r = 0; r < nf; ++r) w.row(r) = initial_guess.row(free[r]);
  }
  result.status = base_->solver().solve(f, w);  // w = K^{-1} f
  if (!result.status.success) return result;

  const Index p = extra_unknowns();
  Eigen::MatrixXd x;
  Eigen::MatrixXd mu(p, m);
  if (p > 0) {
    // [g; a] - M^T w: for a released h, (E^T N c)_h - (Q u)_h with u = w on F0, the hard values
    // on the base's hard unknowns still hard, 0 on the released; for an added u, a_u - w_u.
    std::vector<Index> value_row(n, -1);
    for (size_t k = 0; k < hard_.size(); ++k) value_row[hard_[k]] = static_cast<Index>(k);
    const SparseMatrix& Q = base_->hard_columns();  // Q(:, h) for the base's hard h
    for (Index a = 0; a < p; ++a) {
      const Extra& e = extra_[a];
      if (e.released) {
        Eigen::RowVectorXd row = full_rhs.row(e.unknown);
        for (SparseMatrix::InnerIterator it(Q, e.base_index); it; ++it) {
          const Index r = it.row();
          if (base_free_position_[r] >= 0)
            row -= it.value() * w.row(base_free_position_[r]);
          else if (value_row[r] >= 0)
            row -= it.value() * hard_values.row(value_row[r]);
        }
        mu.row(a) = row;
      } else {
        mu.row(a) = hard_values.row(value_row[e.unknown]) - w.row(e.base_index);
      }
    }
    // mu = S^{-1} rhs with S = D V diag(l) V^T D.
    const Eigen::MatrixXd scaled = schur_scale_.asDiagonal().inverse() * mu;
    mu = schur_scale_.asDiagonal().inverse() *
         (schur_vectors_ * (schur_values_.cwiseInverse().asDiagonal() * (schur_vectors_.transpose() * scaled)));
    if (kept_) {
      x = w - solved_columns_ * mu;
    } else {
      // x = K^{-1} (f - M mu)
      for (Index a = 0; a < p; ++a) {
        const Extra& e = extra_[a];
        if (e.released) {
          for (SparseMatrix::InnerIterator it(base_->free_fixed_block(), e.base_index); it; ++it)
            f.row(it.row()) -= it.value() * mu.row(a);
        } else {
          f.row(e.base_index) -= mu.row(a);
        }
      }
      x = w;  // the first solution as the second's initial guess (iterative solvers)
      result.status = base_->solver().solve(f, x);
      if (!result.status.success) return result;
    }
  } else {
    x = std::move(w);
  }
  result.solution.resize(n, m);
  for (Index r = 0; r < nf; ++r) result.solution.row(free[r]) = x.row(r);
  for (Index a = 0; a < p; ++a)
    if (extra_[a].released) result.solution.row(extra_[a].unknown) = mu.row(a);
  for (size_t k = 0; k < hard_.size(); ++k) result.solution.row(hard_[k]) = hard_values.row(static_cast<Index>(k));
  return result;
}

}  // namespace sqe
