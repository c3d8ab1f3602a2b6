#pragma once
// A user's energy given by arrays: the local operator E_t and target c_t of every element, held in
// C++ so that the parallel assembly never calls back into Python.
#include <vector>

#include "sqe/energy.h"

namespace sqe::python {

/// Piecewise-constant energy with stored local operators and targets.
///   coupled:        operators T x n x (k d), targets T x n      (one unknown vector, d|V|)
///   per-coordinate: operators T x n x k,     targets T x n x d  (d columns sharing one operator)
/// k = simplex size (3 or 4); columns in element vertex order (coupled: u_i coordinates first).
class ArrayEnergy final : public Energy {
 public:
  /// `operators`, `targets`: C-order data of the shapes above. Throws InvalidArgument when n or the
  /// operator's columns exceed 16 (kMaxLocalRows / kMaxLocalColumns) or `needed` < 1.
  ArrayEnergy(Mesh mesh, EnergyForm form, int components, int coordinates, std::vector<double> operators,
              std::vector<double> targets, int constrained_vertices_needed);

  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return n_; }
  int coordinates() const override { return d_; }
  EnergyForm form() const override { return form_; }
  void local_operator(Index t, LocalMatrix& op) const override;
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;
  int constrained_vertices_needed() const override { return needed_; }

  /// Columns of a local operator: k d (coupled) or k.
  int operator_columns() const;
  /// Columns of a local target: 1 (coupled) or d.
  int target_columns() const { return form_ == EnergyForm::coupled ? 1 : d_; }
  /// Targets in the assembled layout: rows n*t + a, target_columns() columns.   n|T| x columns
  Eigen::MatrixXd assembled_targets(const std::vector<double>& targets) const;

 private:
  Mesh mesh_;
  EnergyForm form_;
  int n_, d_, needed_;
  std::vector<double> operators_;
  std::vector<double> targets_;
};

}  // namespace sqe::python
