#include "cholmod_bisected.h"

#include <Eigen/CholmodSupport>

#include <algorithm>
#include <limits>
#include <mutex>

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include "cholmod_support.h"
#include "openblas_threads.h"
#include "solvers.h"

namespace sqe {
namespace {

/// Both halves' work at once, `work(half index)`; one after the other where the BLAS must not be
/// called from two threads at once (openblas_threads.h). Isolated: a thread waiting for its
/// sibling must not pick up a caller's task that could use this factorisation (its caller holds
/// the backend's lock).
template <class Work>
void on_both_halves(const Work& work) {
  if (!blas_takes_concurrent_calls()) {
    work(0);
    work(1);
    return;
  }
  tbb::this_task_arena::isolate([&] { tbb::parallel_invoke([&] { work(0); }, [&] { work(1); }); });
}

/// CHOLMOD's view of a CSC matrix (not copied), read as symmetric through its lower triangle.
cholmod_sparse symmetric_lower_view(int rows, int cols, const int* col_start, const int* row, const int* col_count,
                                    const double* value) {
  cholmod_sparse view{};
  view.nrow = static_cast<size_t>(rows);
  view.ncol = static_cast<size_t>(cols);
  view.nzmax = static_cast<size_t>(col_start[cols]);
  view.p = const_cast<int*>(col_start);
  view.i = const_cast<int*>(row);
  view.nz = const_cast<int*>(col_count);
  view.x = const_cast<double*>(value);
  view.stype = -1;
  view.itype = CHOLMOD_INT;
  view.xtype = value ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = col_count ? 0 : 1;
  return view;
}

}  // namespace

BisectedCholesky::BisectedCholesky() {
  for (Half& half : halves_) {
    cholmod_start(&half.common);
    half.common.print = 0;  // a refused matrix is a status, not a message on stderr
  }
}

BisectedCholesky::~BisectedCholesky() {
  for (Half& half : halves_) {
    cholmod_free_factor(&half.factor, &half.common);
    cholmod_free_factor(&half.symbolic, &half.common);
    cholmod_finish(&half.common);
  }
}

std::unique_ptr<BisectedCholesky> BisectedCholesky::analyze(const Eigen::SparseMatrix<double>& matrix,
                                                            Eigen::Index max_separator, double max_dense_share,
                                                            double nested_dissection_from, std::string* why_not) {
  std::unique_ptr<BisectedCholesky> split(new BisectedCholesky);
  const int n = static_cast<int>(matrix.rows());
  split->n_ = n;
  cholmod_sparse view =
      symmetric_lower_view(n, n, matrix.outerIndexPtr(), matrix.innerIndexPtr(), nullptr, matrix.valuePtr());
  std::vector<int> part(static_cast<size_t>(n));  // 0, 1: the halves, 2: the separator
  const SuiteSparse_long separator = cholmod_bisect(&view, nullptr, 0, /*compress=*/1, part.data(), &split->halves_[0].common);
  if (separator < 0) {
    *why_not = split->halves_[0].common.status == CHOLMOD_NOT_INSTALLED ? "this CHOLMOD has no METIS (cholmod_bisect)"
                                                                         : "cholmod_bisect failed";
    return nullptr;
  }
  if (separator > max_separator) {
    *why_not = "the separator has " + std::to_string(separator) + " unknowns, more than " + std::to_string(max_separator);
    return nullptr;
  }
  const auto in_half = [&](int which) { return std::count(part.begin(), part.end(), which); };
  if (in_half(0) == 0 || in_half(1) == 0) {
    *why_not = "the separator leaves a half empty";
    return nullptr;
  }
  std::vector<int> separator_index(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i)
    if (part[i] == 2) {
      separator_index[i] = static_cast<int>(split->separator_.size());
      split->separator_.push_back(i);
    }
  const int* col_start = matrix.outerIndexPtr();
  const int* row = matrix.innerIndexPtr();
  for (int column : split->separator_)
    for (int q = col_start[column]; q < col_start[column + 1]; ++q)
      if (separator_index[row[q]] >= separator_index[column])  // the lower triangle; -1: not separator
        split->ss_.push_back({separator_index[row[q]], separator_index[column], q});

  std::string why[2];
  bool ok[2] = {false, false};
  on_both_halves([&](int k) {
    const FewerOpenMpThreads openmp;
    ok[k] = split->analyze_half(split->halves_[k], matrix, part, k, nested_dissection_from, &why[k]);
  });
  for (int k = 0; k < 2; ++k)
    if (!ok[k]) {
      *why_not = why[k];
      return nullptr;
    }
  // The dense step (T_k T_k^T twice and the Cholesky of S: about s^3 flops) against the halves.
  const double s = static_cast<double>(separator);
  if (s * s * s > max_dense_share * (split->halves_[0].flops + split->halves_[1].flops)) {
    *why_not = "the separator's dense Schur complement (" + std::to_string(separator) +
               " unknowns) would cost too large a share of the factorisation";
    return nullptr;
  }
  return split;
}

bool BisectedCholesky::analyze_half(Half& half, const Eigen::SparseMatrix<double>& matrix, const std::vector<int>& part,
                                    int which, double nested_dissection_from, std::string* why_not) {
  const int n = static_cast<int>(matrix.rows());
  for (int i = 0; i < n; ++i)
    if (part[i] == which) half.global.push_back(i);
  half.interior = static_cast<int>(half.global.size());
  half.global.insert(half.global.end(), separator_.begin(), separator_.end());
  const int size = static_cast<int>(half.global.size());
  std::vector<int> local(static_cast<size_t>(n), -1);
  for (int j = 0; j < size; ++j) local[half.global[j]] = j;

  // The bordered half's lower triangle in local numbering: per column the half's own rows, then
  // the separator's, each ascending (local numbers follow the matrix's within each group).
  const int* col_start = matrix.outerIndexPtr();
  const int* row = matrix.innerIndexPtr();
  std::vector<int> interior_count(static_cast<size_t>(half.interior));  // rows of each column inside the half
  half.col_start.assign(1, 0);
  for (int j = 0; j < size; ++j) {
    const int column = half.global[j];
    for (int pass = 0; pass < 2; ++pass) {
      for (int q = col_start[column]; q < col_start[column + 1]; ++q) {
        const int r = local[row[q]];
        if (r < j || (r < half.interior) != (pass == 0)) continue;
        half.row.push_back(r);
        half.source.push_back(q);
      }
      if (pass == 0 && j < half.interior) interior_count[j] = static_cast<int>(half.row.size()) - half.col_start[j];
    }
    half.col_start.push_back(static_cast<int>(half.row.size()));
  }
  half.value.resize(half.row.size());

  // The half's own block (its leading columns, their leading rows) ordered by AMD, or by
  // CHOLMOD's nested dissection when AMD's factor costs nested_dissection_from flops per
  // unknown or more (the whole matrix's rule, see the cholmod backend); the separator after.
  cholmod_sparse own = symmetric_lower_view(half.interior, half.interior, half.col_start.data(), half.row.data(),
                                            interior_count.data(), nullptr);
  cholmod_sparse bordered =
      symmetric_lower_view(size, size, half.col_start.data(), half.row.data(), nullptr, nullptr);
  half.common.nmethods = 1;
  half.common.method[0].ordering = CHOLMOD_GIVEN;
  half.common.supernodal = CHOLMOD_SUPERNODAL;
  const int s = static_cast<int>(separator_.size());
  // The postorder of the elimination tree keeps the separator last when it is connected
  // through the half, and makes larger supernodes; a separator node that the half does not
  // reach may be moved forward, and then the order is taken as it is.
  auto analyse = [&](const std::vector<int>& order) {
    half.common.postorder = 1;
    cholmod_factor* factor = cholmod_analyze_p(&bordered, const_cast<int*>(order.data()), nullptr, 0, &half.common);
    if (!factor) return factor;
    const int* perm = static_cast<const int*>(factor->Perm);
    if (std::all_of(perm + size - s, perm + size, [&](int unknown) { return unknown >= half.interior; })) return factor;
    cholmod_free_factor(&factor, &half.common);
    half.common.postorder = 0;
    return cholmod_analyze_p(&bordered, const_cast<int*>(order.data()), nullptr, 0, &half.common);
  };
  std::vector<int> order(static_cast<size_t>(size));
  for (int j = half.interior; j < size; ++j) order[j] = j;
  if (!cholmod_amd(&own, nullptr, 0, order.data(), &half.common)) {
    *why_not = "AMD failed on a half";
    return false;
  }
  half.factor = analyse(order);
  half.flops = half.common.fl;
  if (half.factor && half.flops >= nested_dissection_from * static_cast<double>(size)) {
    std::vector<int> parent(static_cast<size_t>(half.interior)), member(static_cast<size_t>(half.interior));
    SuiteSparse_long dissected_parts;
    {
      // METIS keeps its random state in globals: the two halves' dissections, run at once,
      // would interleave it and give orderings (and factors) that vary from run to run.
      static std::mutex metis;
      const std::lock_guard<std::mutex> one_at_a_time(metis);
      dissected_parts = cholmod_nested_dissection(&own, nullptr, 0, order.data(), parent.data(), member.data(), &half.common);
    }
    if (dissected_parts >= 0) {
      cholmod_factor* dissected = analyse(order);
      if (dissected && half.common.fl < half.flops) {
        cholmod_free_factor(&half.factor, &half.common);
        half.factor = dissected;
        half.flops = half.common.fl;
      } else {
        cholmod_free_factor(&dissected, &half.common);
      }
    }
  }
  if (!half.factor) {
    *why_not = "the symbolic analysis of a half failed";
    return false;
  }
  const int* perm = static_cast<const int*>(half.factor->Perm);
  half.slot.resize(static_cast<size_t>(s));
  for (int a = 0; a < s; ++a) {
    half.slot[a] = perm[size - s + a] - half.interior;
    if (half.slot[a] < 0) {
      *why_not = "CHOLMOD's analysis moved the separator from the end";
      return false;
    }
  }
  half.symbolic = cholmod_copy_factor(half.factor, &half.common);
  if (!half.symbolic) {
    *why_not = "out of memory";
    return false;
  }
  return true;
}

bool BisectedCholesky::factorize_half(Half& half, const double* values, double& min_diagonal, double& max_diagonal) {
  for (size_t q = 0; q < half.source.size(); ++q) half.value[q] = values[half.source[q]];
  if (!restore_supernodal_analysis(half.factor, half.symbolic, &half.common)) return false;
  const int size = static_cast<int>(half.global.size());
  cholmod_sparse bordered =
      symmetric_lower_view(size, size, half.col_start.data(), half.row.data(), nullptr, half.value.data());
  if (!cholmod_factorize(&bordered, half.factor, &half.common) || half.common.status != CHOLMOD_OK ||
      half.factor->minor < half.factor->n)
    return false;

  // T: the trailing s x s block; the diagonal of the rest, for the pivot ratio.
  const int s = static_cast<int>(separator_.size()), first = size - s;
  half.trailing.setZero(s, s);
  const auto* super = static_cast<const int*>(half.factor->super);
  const auto* row_start = static_cast<const int*>(half.factor->pi);
  const auto* value_start = static_cast<const int*>(half.factor->px);
  const auto* rows = static_cast<const int*>(half.factor->s);
  const auto* x = static_cast<const double*>(half.factor->x);
  min_diagonal = std::numeric_limits<double>::infinity();
  max_diagonal = 0.0;
  for (size_t j = 0; j < half.factor->nsuper; ++j) {
    const int first_column = super[j], end_column = super[j + 1];
    const int height = row_start[j + 1] - row_start[j];
    const double* block = x + value_start[j];  // height x (end - first) column-major
    for (int c = first_column; c < end_column; ++c) {
      const double* column = block + static_cast<size_t>(c - first_column) * height;
      if (c < first) {
        min_diagonal = std::min(min_diagonal, column[c - first_column]);
        max_diagonal = std::max(max_diagonal, column[c - first_column]);
        continue;
      }
      for (int r = c - first_column; r < height; ++r) half.trailing(rows[row_start[j] + r] - first, c - first) = column[r];
    }
  }
  return true;
}

SolverStatus BisectedCholesky::factorize(const Eigen::SparseMatrix<double>& matrix, const DirectOptions& options) {
  bool ok[2] = {false, false};
  double low[2], high[2];
  on_both_halves([&](int k) {
    const FewerOpenMpThreads openmp;
    const SingleThreadedBlas blas;
    ok[k] = factorize_half(halves_[k], matrix.valuePtr(), low[k], high[k]);
  });
  const SolverStatus not_positive_definite = SolverStatus::failure(
      "cholmod: matrix is not positive definite; an unconstrained component or a degenerate element?");
  if (!ok[0] || !ok[1]) return not_positive_definite;

  // S = T_0 T_0^T + T_1 T_1^T - ASS in the separator's order (each T in its factor's order).
  const Eigen::Index s = separator_size();
  Eigen::MatrixXd schur = Eigen::MatrixXd::Zero(s, s);
  for (const Half& half : halves_) {
    const Eigen::MatrixXd product = half.trailing.triangularView<Eigen::Lower>() * half.trailing.transpose();
    for (Eigen::Index b = 0; b < s; ++b)
      for (Eigen::Index a = 0; a < s; ++a) schur(half.slot[a], half.slot[b]) += product(a, b);
  }
  const double* values = matrix.valuePtr();
  for (const auto& [r, c, q] : ss_) {
    schur(r, c) -= values[q];
    if (r != c) schur(c, r) -= values[q];
  }
  schur_.compute(schur);
  if (schur_.info() != Eigen::Success) return not_positive_definite;
  double min_diagonal = std::min(low[0], low[1]), max_diagonal = std::max(high[0], high[1]);
  if (s > 0) {
    min_diagonal = std::min(min_diagonal, schur_.matrixLLT().diagonal().minCoeff());
    max_diagonal = std::max(max_diagonal, schur_.matrixLLT().diagonal().maxCoeff());
  }
  const double ratio = min_diagonal / max_diagonal;
  SolverStatus status = pivot_ratio_status("cholmod", ratio * ratio, options, n_);
  // The halves' factors, their trailing blocks T (s x s each) and chol(S).
  status.factor_entries = factor_values(halves_[0].factor) + factor_values(halves_[1].factor) + 3LL * s * s;
  return status;
}

bool BisectedCholesky::solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const {
  const Eigen::Index columns = rhs.cols(), s = separator_size();
  std::array<Eigen::MatrixXd, 2> forward;  // [f_k; g_k] of each half, in its factor's order
  bool ok[2] = {false, false};
  const auto substitute = [](const Half& half, int system, Eigen::MatrixXd& vectors) {
    cholmod_dense view = Eigen::viewAsCholmod(vectors);
    cholmod_dense* result = cholmod_solve(system, half.factor, &view, const_cast<cholmod_common*>(&half.common));
    if (!result) return false;
    vectors = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(result->x), vectors.rows(), vectors.cols());
    cholmod_free_dense(&result, const_cast<cholmod_common*>(&half.common));
    return true;
  };
  on_both_halves([&](int k) {
    const Half& half = halves_[k];
    const int size = static_cast<int>(half.global.size());
    const auto* perm = static_cast<const int*>(half.factor->Perm);
    Eigen::MatrixXd& f = forward[k];
    f.setZero(size, columns);
    for (int position = 0; position < size - s; ++position) f.row(position) = rhs.row(half.global[perm[position]]);
    ok[k] = substitute(half, CHOLMOD_L, f);
  });
  if (!ok[0] || !ok[1]) return false;

  Eigen::MatrixXd separator_rhs(s, columns);
  for (Eigen::Index a = 0; a < s; ++a) separator_rhs.row(a) = rhs.row(separator_[a]);
  for (int k = 0; k < 2; ++k) {
    const Half& half = halves_[k];
    const Eigen::MatrixXd coupled = half.trailing.triangularView<Eigen::Lower>() * forward[k].bottomRows(s);
    for (Eigen::Index a = 0; a < s; ++a) separator_rhs.row(half.slot[a]) += coupled.row(a);
  }
  const Eigen::MatrixXd on_separator = schur_.solve(separator_rhs);

  solution.resize(n_, columns);
  on_both_halves([&](int k) {
    const Half& half = halves_[k];
    const int size = static_cast<int>(half.global.size());
    Eigen::MatrixXd in_order(s, columns);  // x_S in this factor's order
    for (Eigen::Index a = 0; a < s; ++a) in_order.row(a) = on_separator.row(half.slot[a]);
    Eigen::MatrixXd& b = forward[k];
    b.bottomRows(s) = half.trailing.transpose().triangularView<Eigen::Upper>() * in_order;
    ok[k] = substitute(half, CHOLMOD_Lt, b);
    if (!ok[k]) return;
    const auto* perm = static_cast<const int*>(half.factor->Perm);
    for (int position = 0; position < size - s; ++position) solution.row(half.global[perm[position]]) = b.row(position);
  });
  if (!ok[0] || !ok[1]) return false;
  for (Eigen::Index a = 0; a < s; ++a) solution.row(separator_[a]) = on_separator.row(a);
  return true;
}

void BisectedCholesky::make_simplicial() {
  on_both_halves([&](int k) { make_simplicial_without_zeros(halves_[k].factor, &halves_[k].common); });
}

}  // namespace sqe
