#pragma once
// Typed helpers for writing energies (header-only):
//  - LocalEnergy: fixed-size local operator and target, so a wrong shape is a compile error;
//  - ResidualEnergy: one templated per-element residual r_t(U_t), affine in U_t, from which the
//    local operator follows by forward-mode automatic differentiation (Eigen's AutoDiffScalar)
//    and the target is -r_t(0). The same template instantiates with ceres::Jet, so a nonlinear
//    reference can minimise exactly the residual the energy is written with.
#include <Eigen/Core>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>
#include <utility>

#include "sqe/energy.h"
#include "sqe/errors.h"

namespace sqe {

/// Base of piecewise-constant energies with compile-time shapes:
///   N components per element, K vertices per element, D coordinates per vertex.
/// Derived implements
///   Operator element_operator(Index t) const;                               N x (K D) or N x K
///   Target element_target(Index t, const Eigen::MatrixXd& state) const;     N x 1 or N x D
/// with exactly these return types (checked at compile time).
template <class Derived, int N, int K, int D, EnergyForm Form = EnergyForm::coupled>
class LocalEnergy : public Energy {
 public:
  static constexpr int kColumns = Form == EnergyForm::coupled ? K * D : K;
  static constexpr int kTargetColumns = Form == EnergyForm::coupled ? 1 : D;
  static_assert(N >= 1 && N <= kMaxLocalRows, "N must be in [1, kMaxLocalRows]");
  static_assert(K >= 3 && K <= 4, "elements are triangles (K = 3) or tets (K = 4)");
  static_assert(kColumns <= kMaxLocalColumns, "the local operator is wider than kMaxLocalColumns");
  /// E_t.                N x (K D) (coupled) or N x K (per-coordinate)
  using Operator = Eigen::Matrix<double, N, kColumns>;
  /// c_t.                N x 1 (coupled) or N x D (per-coordinate)
  using Target = Eigen::Matrix<double, N, kTargetColumns>;

  /// Throws MeshError unless the mesh's elements have K vertices.
  explicit LocalEnergy(Mesh mesh) : mesh_(std::move(mesh)) {
    if (mesh_.simplex_size() != K)
      throw MeshError("this energy needs elements of " + std::to_string(K) + " vertices, the mesh has " +
                      std::to_string(mesh_.simplex_size()));
  }

  const Mesh& mesh() const final { return mesh_; }
  int components() const final { return N; }
  int coordinates() const final { return D; }
  EnergyForm form() const final { return Form; }

  void local_operator(Index t, LocalMatrix& op) const final {
    static_assert(std::is_same_v<decltype(derived().element_operator(t)), Operator>,
                  "element_operator must return LocalEnergy::Operator (N x columns)");
    op = derived().element_operator(t);
  }
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const final {
    static_assert(std::is_same_v<decltype(derived().element_target(t, state)), Target>,
                  "element_target must return LocalEnergy::Target (N x target columns)");
    target = derived().element_target(t, state);
  }

 protected:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
  Mesh mesh_;
};

/// Base of energies written as a residual. Derived implements one template
/// ```
/// template <class T>
/// void residual(Index t, const Eigen::Matrix<T, K, D>& U, const Eigen::MatrixXd& state,
///               Eigen::Matrix<T, N, R>& r) const;
/// ```
/// with U_t the element's K vertices' unknowns (row j = vertex j of the element, as in the
/// mesh), R = 1 (coupled) or D (per-coordinate: column c of r may depend on column c of U only,
/// and the same way for every c), `state` the current solution (|V| x D, may be empty) that
/// targets of iterative methods depend on. The residual must be affine in U (a quadratic
/// energy): E_t is its Jacobian, c_t = -r_t(0).
template <class Derived, int N, int K, int D, EnergyForm Form = EnergyForm::coupled>
class ResidualEnergy : public LocalEnergy<Derived, N, K, D, Form> {
  using Base = LocalEnergy<Derived, N, K, D, Form>;

 public:
  using typename Base::Operator;
  using typename Base::Target;
  using Base::kColumns;
  using Base::kTargetColumns;
  /// Forward-mode dual number with one derivative per column of E_t.
  using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, kColumns, 1>>;

  using Base::Base;

  /// The Jacobian of the residual at U = 0 (exact for an affine residual).
  Operator element_operator(Index t) const {
    Eigen::Matrix<Dual, K, D> U;
    for (int j = 0; j < K; ++j)
      for (int c = 0; c < D; ++c) {
        U(j, c).value() = 0.0;
        U(j, c).derivatives().setZero();
        // Coupled: column D j + c is coordinate c of vertex j. Per-coordinate: E_t acts on each
        // column alike, so the first column's derivatives are E_t.
        if (Form == EnergyForm::coupled)
          U(j, c).derivatives()(D * j + c) = 1.0;
        else if (c == 0)
          U(j, c).derivatives()(j) = 1.0;
      }
    Eigen::Matrix<Dual, N, kTargetColumns> r;
    this->derived().residual(t, U, Eigen::MatrixXd(), r);
    Operator op;
    for (int a = 0; a < N; ++a) op.row(a) = r(a, 0).derivatives().transpose();
    return op;
  }

  /// -r_t(0; state).
  Target element_target(Index t, const Eigen::MatrixXd& state) const {
    const Eigen::Matrix<double, K, D> zero = Eigen::Matrix<double, K, D>::Zero();
    Target r;
    this->derived().residual(t, zero, state, r);
    return -r;
  }
};

}  // namespace sqe
