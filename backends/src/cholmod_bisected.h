#pragma once
// A sparse SPD factorisation split in two by a vertex separator of the matrix graph, for the
// two cores a factorisation otherwise leaves one of idle (private to the cholmod backend).
//
// With the unknowns ordered [half 0 | half 1 | separator S] the matrix is
//   A = [A00 0 A0S; 0 A11 A1S; AS0 AS1 ASS]          (n x n, the halves m0 and m1, S s x s)
// and each bordered half [Akk AkS; ASk ASS] is factorised by CHOLMOD with S ordered last:
//   L_k = [Lkk 0; LSk T_k],  T_k T_k^T = ASS - ASk Akk^-1 AkS.
// The halves share nothing, so they are analysed, factorised and solved on two threads; the
// separator's Schur complement  ASS - sum_k ASk Akk^-1 AkS = T_0 T_0^T + T_1 T_1^T - ASS  is a
// dense s x s Cholesky. A solve is one forward and one backward substitution per half:
//   L_k [f_k; g_k] = [b_k; 0]   gives  ASk Akk^-1 b_k = -T_k g_k,
//   x_S = S^-1 (b_S + sum_k T_k g_k),
//   L_k^T [x_k; x_S] = [f_k; T_k^T x_S].
// Each half is one CHOLMOD call at a time, so its numbers do not depend on the thread count.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <cholmod.h>

#include "sqe/linear_solver.h"

namespace sqe {

class BisectedCholesky {
 public:
  /// Splits `matrix` (n x n, both triangles stored, the lower one read) with METIS's vertex
  /// separator (cholmod_bisect) and analyses the two bordered halves, each ordered by AMD, or
  /// by CHOLMOD's nested dissection when AMD's factor of the half costs at least
  /// `nested_dissection_from` flops per unknown (and nested dissection's costs fewer). Null
  /// when the split cannot be made or does not pay: a separator larger than `max_separator`
  /// (its dense s x s blocks), a dense step (~s^3 flops) above `max_dense_share` of the halves'
  /// factorisation flops, an empty half, or a CHOLMOD failure; `why_not` then says which.
  static std::unique_ptr<BisectedCholesky> analyze(const Eigen::SparseMatrix<double>& matrix, Eigen::Index max_separator,
                                                   double max_dense_share, double nested_dissection_from,
                                                   std::string* why_not);
  ~BisectedCholesky();
  BisectedCholesky(const BisectedCholesky&) = delete;
  BisectedCholesky& operator=(const BisectedCholesky&) = delete;

  /// Numeric factorisation of `matrix` (the analysed pattern): both halves, then the separator's
  /// Schur complement. The status carries the pivot ratio of the whole factor
  /// [L00 0 0; 0 L11 0; LS0 LS1 chol(S)] (its diagonal is that of L00, L11 and chol(S)).
  SolverStatus factorize(const Eigen::SparseMatrix<double>& matrix, const DirectOptions& options);
  /// X = A^-1 B (n x m). False when CHOLMOD fails. One call at a time (the halves' workspaces).
  bool solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const;
  /// Both halves' factors in CHOLMOD's simplicial form without the relaxed supernodes' zeros
  /// (faster back-substitution); the next factorize starts from the analysis again.
  void make_simplicial();

  Eigen::Index separator_size() const { return static_cast<Eigen::Index>(separator_.size()); }

 private:
  struct Half {
    cholmod_common common;
    cholmod_factor* factor = nullptr;    // numeric: supernodal, or simplicial after make_simplicial
    cholmod_factor* symbolic = nullptr;  // the supernodal analysis, to factorise after make_simplicial
    std::vector<int> global;             // local unknown -> the matrix's: this half's, then the separator
    int interior = 0;                    // how many of `global` are this half's own
    double flops = 0;                    // of the chosen analysis (CHOLMOD's estimate)
    std::vector<int> col_start, row;     // the bordered half, lower triangle, local numbering (CSC)
    std::vector<int> source;             // where each stored value sits in the matrix's valuePtr()
    std::vector<double> value;
    std::vector<int> slot;               // the factor's last s positions -> separator index
    Eigen::MatrixXd trailing;            // T (s x s, lower), rows and columns in the factor's order
  };
  BisectedCholesky();
  bool analyze_half(Half& half, const Eigen::SparseMatrix<double>& matrix, const std::vector<int>& part, int which,
                    double nested_dissection_from, std::string* why_not);
  bool factorize_half(Half& half, const double* values, double& min_diagonal, double& max_diagonal);

  std::array<Half, 2> halves_;
  std::vector<int> separator_;            // separator index -> the matrix's unknown
  std::vector<std::array<int, 3>> ss_;    // lower entries of ASS: row, column (separator indices), source
  Eigen::LLT<Eigen::MatrixXd> schur_;
  Eigen::Index n_ = 0;
};

}  // namespace sqe
