#include "array_energy.h"

#include <string>

#include "sqe/errors.h"

namespace sqe::python {

ArrayEnergy::ArrayEnergy(Mesh mesh, EnergyForm form, int components, int coordinates, std::vector<double> operators,
                         std::vector<double> targets, int constrained_vertices_needed)
    : mesh_(std::move(mesh)), form_(form), n_(components), d_(coordinates), needed_(constrained_vertices_needed),
      operators_(std::move(operators)), targets_(std::move(targets)) {
  if (n_ < 1 || n_ > kMaxLocalRows)
    throw InvalidArgument("an energy has 1 to " + std::to_string(kMaxLocalRows) + " components per element, got " +
                          std::to_string(n_));
  if (operator_columns() > kMaxLocalColumns)
    throw InvalidArgument("a local operator has at most " + std::to_string(kMaxLocalColumns) + " columns, got " +
                          std::to_string(operator_columns()));
  if (d_ < 1) throw InvalidArgument("an energy needs at least one coordinate per vertex");
  if (needed_ < 1) throw InvalidArgument("constrained_vertices_needed must be >= 1, got " + std::to_string(needed_));
  const size_t T = static_cast<size_t>(mesh_.element_count());
  if (operators_.size() != T * n_ * operator_columns() || targets_.size() != T * n_ * target_columns())
    throw InvalidArgument("ArrayEnergy: operator or target data of the wrong size");
}

int ArrayEnergy::operator_columns() const {
  const int k = mesh_.simplex_size();
  return form_ == EnergyForm::coupled ? k * d_ : k;
}

void ArrayEnergy::local_operator(Index t, LocalMatrix& op) const {
  const int cols = operator_columns();
  op.resize(n_, cols);
  const double* p = operators_.data() + static_cast<size_t>(t) * n_ * cols;
  for (int a = 0; a < n_; ++a)
    for (int j = 0; j < cols; ++j) op(a, j) = p[a * cols + j];
}

void ArrayEnergy::local_target(Index t, const Eigen::MatrixXd&, LocalMatrix& target) const {
  const int cols = target_columns();
  target.resize(n_, cols);
  const double* p = targets_.data() + static_cast<size_t>(t) * n_ * cols;
  for (int a = 0; a < n_; ++a)
    for (int j = 0; j < cols; ++j) target(a, j) = p[a * cols + j];
}

Eigen::MatrixXd ArrayEnergy::assembled_targets(const std::vector<double>& targets) const {
  const int cols = target_columns();
  // C order T x n x cols is row n*t + a, column j: a row-major (n T) x cols matrix.
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(targets.data(), static_cast<Eigen::Index>(n_) * mesh_.element_count(), cols);
}

}  // namespace sqe::python
