#pragma once
// The exact minimiser, with Ceres Solver, of an energy written as a ResidualEnergy, in the
// smoothed norm W_n = (1 - beta) A_n + beta D_n^T B_n D_n (paper, eq. 9). W_n maps exactly onto
// least-squares residual blocks (docs/references.md):
//   sqrt((1 - beta) A_t) r_t(U_t)                       one block per element t,
//   sqrt(beta B_e) (r_l(e)(U_l(e)) - r_r(e)(U_r(e)))    one block per interior facet e (beta > 0),
//   sqrt(w_i) (u_i - target_i)                          one block per soft-constrained vertex,
// one parameter block of d doubles per vertex, hard-constrained vertices' blocks held constant at
// their targets. Derivatives come by automatic differentiation (ceres::Jet) of the same templated
// residual the energy's linear operator is derived from, so the residual need not be affine: for
// a quadratic energy this reproduces the backends' solution, for a nonlinear one it is the
// nonlinear reference.
//
// Ceres' cost is half the sum of squares: cost = (||r||^2_{W_n} + sum_i w_i |u_i - target_i|^2) / 2,
// so ReferenceResult::energy = 2 cost is comparable with MinimizerResult::energy.
#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "sqe/energy_minimizer.h"
#include "sqe/local_energy.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

/// Options of the Ceres solve (a subset of ceres::Solver::Options, with their meaning there).
struct CeresOptions {
  /// Threads for residual and Jacobian evaluation and the linear solver; >= 1. Results are
  /// deterministic for a fixed thread count.
  int threads = 1;
  /// Cap on trust-region iterations; >= 1.
  int max_iterations = 200;
  /// Stop when |delta cost| / cost < function_tolerance; in [0, 1).
  double function_tolerance = 1e-14;
  /// Stop when max |x - Proj(x - g(x))| < gradient_tolerance; >= 0.
  double gradient_tolerance = 1e-14;
  /// Stop when |delta x| < parameter_tolerance (|x| + parameter_tolerance); >= 0.
  double parameter_tolerance = 1e-14;
  /// A ceres::LinearSolverType name: "SPARSE_NORMAL_CHOLESKY" (through SuiteSparse), "DENSE_QR",
  /// "DENSE_NORMAL_CHOLESKY", "CGNR", "SPARSE_SCHUR", "ITERATIVE_SCHUR".
  std::string linear_solver = "SPARSE_NORMAL_CHOLESKY";
  /// Print Ceres' per-iteration progress to stdout.
  bool verbose = false;

  /// Empty when every option is valid, otherwise which option is wrong and why (the first one).
  std::string validate() const;
  bool is_valid(std::string* error = nullptr) const;
};

/// What the Ceres solve found.
struct ReferenceResult {
  bool converged = false;      // Ceres' termination type is CONVERGENCE
  Eigen::MatrixXd positions;   // |V| x d minimiser (vertices in no element keep their start)
  double cost = 0;             // Ceres' final cost: (||E u - c||^2_{W_n} + soft penalty) / 2
  double energy = 0;           // 2 cost: comparable with MinimizerResult::energy (+ soft penalty)
  double initial_cost = 0;     // Ceres' cost at the start
  int iterations = 0;          // trust-region iterations, successful and not
  double seconds = 0;          // Ceres' total time
  std::string message;         // Ceres' termination message
  std::string brief_report;    // ceres::Solver::Summary::BriefReport()
  std::string full_report;     // ceres::Solver::Summary::FullReport()
};

namespace detail {
/// The compile-time shape of a ResidualEnergy<Derived, N, K, D, Form>, deduced from its base.
template <int N, int K, int D, int R>
struct ResidualShape {
  static constexpr int kComponents = N, kVertices = K, kCoordinates = D, kTargetColumns = R;
};
template <class Derived, int N, int K, int D, EnergyForm Form>
ResidualShape<N, K, D, Form == EnergyForm::coupled ? 1 : D> residual_shape(const ResidualEnergy<Derived, N, K, D, Form>*);
template <class E>
using ShapeOf = decltype(residual_shape(static_cast<const E*>(nullptr)));

/// ceres::AutoDiffCostFunction with M parameter blocks of D doubles (M = 3, 4 or 5).
template <class F, int Residuals, int D, int M>
struct AutoDiffOf;
template <class F, int Residuals, int D>
struct AutoDiffOf<F, Residuals, D, 3> {
  using type = ceres::AutoDiffCostFunction<F, Residuals, D, D, D>;
};
template <class F, int Residuals, int D>
struct AutoDiffOf<F, Residuals, D, 4> {
  using type = ceres::AutoDiffCostFunction<F, Residuals, D, D, D, D>;
};
template <class F, int Residuals, int D>
struct AutoDiffOf<F, Residuals, D, 5> {
  using type = ceres::AutoDiffCostFunction<F, Residuals, D, D, D, D, D>;
};

/// Shapes and indices of a Ceres reference problem; throws InvalidArgument naming the first one
/// that is wrong.
void check_reference_inputs(const Mesh& mesh, int coordinates, const SmoothingNorm& norm,
                                        const VertexConstraints& constraints, const Eigen::MatrixXd& hard_positions,
                                        const Eigen::MatrixXd& soft_positions, const Eigen::MatrixXd& start,
                                        const CeresOptions& options);
ceres::Solver::Options solver_options(const CeresOptions& options);
/// Solves `problem`, whose parameter blocks are the rows of `parameters` (|V| x d, row-major).
ReferenceResult solve_reference(ceres::Problem& problem, const CeresOptions& options,
                                const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& parameters);

/// Row j of the element's U gathered from the parameter block of its j-th vertex.
template <class T, int K, int D>
Eigen::Matrix<T, K, D> gather(const std::array<const T*, K>& blocks) {
  Eigen::Matrix<T, K, D> U;
  for (int j = 0; j < K; ++j)
    for (int c = 0; c < D; ++c) U(j, c) = blocks[j][c];
  return U;
}

/// Pointer-per-block call shapes of ceres::AutoDiffCostFunction for 3, 4 or 5 blocks.
template <class Self>
struct BlockArguments {
  template <class T>
  bool operator()(const T* a, const T* b, const T* c, T* out) const {
    return self().evaluate(std::array<const T*, 3>{a, b, c}, out);
  }
  template <class T>
  bool operator()(const T* a, const T* b, const T* c, const T* d, T* out) const {
    return self().evaluate(std::array<const T*, 4>{a, b, c, d}, out);
  }
  template <class T>
  bool operator()(const T* a, const T* b, const T* c, const T* d, const T* e, T* out) const {
    return self().evaluate(std::array<const T*, 5>{a, b, c, d, e}, out);
  }
  const Self& self() const { return static_cast<const Self&>(*this); }
};

/// sqrt((1 - beta) A_t) r_t(U_t): parameter blocks are the element's K vertices in mesh order.
template <class E>
struct ElementResidual : BlockArguments<ElementResidual<E>> {
  using Shape = ShapeOf<E>;
  static constexpr int K = Shape::kVertices, D = Shape::kCoordinates, N = Shape::kComponents,
                       R = Shape::kTargetColumns;
  const E* energy;
  Index element;
  double weight;  // sqrt((1 - beta) A_t)
  const Eigen::MatrixXd* state;
  template <class T>
  bool evaluate(const std::array<const T*, K>& blocks, T* out) const {
    Eigen::Matrix<T, N, R> r;
    energy->residual(element, gather<T, K, D>(blocks), *state, r);
    for (int c = 0; c < R; ++c)
      for (int a = 0; a < N; ++a) out[N * c + a] = weight * r(a, c);
    return true;
  }
};

/// sqrt(beta B_e) (r_l(U_l) - r_r(U_r)): parameter blocks are the K + 1 distinct vertices of the
/// two elements; left_slot[j] / right_slot[j] is the block of the element's j-th vertex.
template <class E>
struct FacetResidual : BlockArguments<FacetResidual<E>> {
  using Shape = ShapeOf<E>;
  static constexpr int K = Shape::kVertices, D = Shape::kCoordinates, N = Shape::kComponents,
                       R = Shape::kTargetColumns;
  const E* energy;
  Index left, right;
  std::array<int, K> left_slot, right_slot;
  double weight;  // sqrt(beta B_e)
  const Eigen::MatrixXd* state;
  template <class T>
  bool evaluate(const std::array<const T*, K + 1>& blocks, T* out) const {
    std::array<const T*, K> l, r;
    for (int j = 0; j < K; ++j) {
      l[j] = blocks[left_slot[j]];
      r[j] = blocks[right_slot[j]];
    }
    Eigen::Matrix<T, N, R> rl, rr;
    energy->residual(left, gather<T, K, D>(l), *state, rl);
    energy->residual(right, gather<T, K, D>(r), *state, rr);
    for (int c = 0; c < R; ++c)
      for (int a = 0; a < N; ++a) out[N * c + a] = weight * (rl(a, c) - rr(a, c));
    return true;
  }
};

/// sqrt(w) (u_i - target_i).
template <int D>
struct SoftResidual {
  double weight;  // sqrt(w)
  Eigen::Matrix<double, D, 1> target;
  template <class T>
  bool operator()(const T* u, T* out) const {
    for (int c = 0; c < D; ++c) out[c] = weight * (u[c] - target(c));
    return true;
  }
};
}  // namespace detail

/// Minimises ||E u - c||^2_{W_n} + sum_i w_i |u_i - target_i|^2 over the vertices' positions with
/// Ceres, for an energy written as a ResidualEnergy<Derived, N, K, D, Form> (coupled, R = 1, or
/// per-coordinate, R = D): the residual is evaluated with ceres::Jet, so it may be nonlinear.
///   energy          the energy; its residual is called with an empty `state`
///   norm            W_n of the energy's mesh (same element count; facets from norm.facets())
///   constraints     hard vertices (held at hard_positions) and soft vertices with weights
///   hard_positions  |hard| x d
///   soft_positions  |soft| x d (0 x 0 without soft constraints)
///   start           |V| x d initial positions; hard rows are replaced by their targets
/// Throws InvalidArgument for a norm of another mesh, bad shapes or NaN, out-of-range or repeated
/// constraint indices, a vertex both hard and soft, or invalid options (CeresOptions::validate).
/// A numerical failure of Ceres is a result with converged false and Ceres' message.
template <class E>
ReferenceResult minimize_with_ceres(const E& energy, const SmoothingNorm& norm, const VertexConstraints& constraints,
                                    const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions,
                                    const Eigen::MatrixXd& start, const CeresOptions& options = {}) {
  using Shape = detail::ShapeOf<E>;
  constexpr int K = Shape::kVertices, D = Shape::kCoordinates, N = Shape::kComponents, R = Shape::kTargetColumns;
  constexpr int kResiduals = N * R;
  const Mesh& mesh = energy.mesh();
  detail::check_reference_inputs(mesh, D, norm, constraints, hard_positions, soft_positions, start, options);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = start;
  for (size_t h = 0; h < constraints.hard_vertices.size(); ++h)
    x.row(constraints.hard_vertices[h]) = hard_positions.row(static_cast<Index>(h));
  auto block = [&](Index v) { return x.data() + D * v; };
  const Eigen::MatrixXd state;  // the residual of a reference depends on U only

  ceres::Problem problem;
  const double beta = norm.beta();
  const Eigen::VectorXd& A = norm.element_weights();
  auto add = [&](auto* cost, auto indices) {
    std::array<double*, std::tuple_size_v<decltype(indices)>> blocks;
    for (size_t j = 0; j < blocks.size(); ++j) blocks[j] = block(indices[j]);
    std::vector<double*> list(blocks.begin(), blocks.end());
    problem.AddResidualBlock(cost, nullptr, list);
  };
  for (Index t = 0; t < mesh.element_count(); ++t) {
    auto* functor = new detail::ElementResidual<E>();
    functor->energy = &energy;
    functor->element = t;
    functor->weight = std::sqrt((1.0 - beta) * A(t));
    functor->state = &state;
    std::array<Index, K> vertices;
    for (int j = 0; j < K; ++j) vertices[j] = mesh.elements(t, j);
    add(new typename detail::AutoDiffOf<detail::ElementResidual<E>, kResiduals, D, K>::type(functor), vertices);
  }
  if (beta > 0) {
    const InteriorFacets& facets = norm.facets();
    const Eigen::VectorXd& B = norm.facet_weights();
    for (Index e = 0; e < facets.count(); ++e) {
      auto* functor = new detail::FacetResidual<E>();
      functor->energy = &energy;
      functor->left = facets.left(e);
      functor->right = facets.right(e);
      functor->weight = std::sqrt(beta * B(e));
      functor->state = &state;
      std::array<Index, K + 1> vertices;
      for (int j = 0; j < K; ++j) vertices[j] = mesh.elements(functor->left, j);
      for (int j = 0; j < K; ++j) functor->left_slot[j] = j;
      int slots = K;
      for (int j = 0; j < K; ++j) {
        const Index v = mesh.elements(functor->right, j);
        int slot = -1;
        for (int s = 0; s < slots; ++s)
          if (vertices[s] == v) slot = s;
        if (slot < 0) {
          if (slots == K + 1) throw MeshError("interior facet " + std::to_string(e) + ": its elements share fewer than " + std::to_string(K - 1) + " vertices");
          slot = slots;
          vertices[slots++] = v;
        }
        functor->right_slot[j] = slot;
      }
      add(new typename detail::AutoDiffOf<detail::FacetResidual<E>, kResiduals, D, K + 1>::type(functor), vertices);
    }
  }
  for (size_t s = 0; s < constraints.soft_vertices.size(); ++s) {
    auto* functor = new detail::SoftResidual<D>();
    functor->weight = std::sqrt(constraints.soft_weights[s]);
    functor->target = soft_positions.row(static_cast<Index>(s)).transpose();
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<detail::SoftResidual<D>, D, D>(functor), nullptr,
                             block(constraints.soft_vertices[s]));
  }
  for (const Index v : constraints.hard_vertices)
    if (problem.HasParameterBlock(block(v))) problem.SetParameterBlockConstant(block(v));
  return detail::solve_reference(problem, options, x);
}

}  // namespace sqe
