#include "sqe/energies/gradient_field.h"

#include "sqe/errors.h"
#include "sqe/gradient_operator.h"

namespace sqe {

GradientFieldEnergy::GradientFieldEnergy(Mesh mesh, int coordinates)
    : mesh_(std::move(mesh)), coordinates_(coordinates) {
  if (coordinates < 1) throw InvalidArgument("a gradient-field energy needs at least one coordinate");
  gradients_ = ElementGradients(mesh_);
}

void GradientFieldEnergy::local_operator(Index t, LocalMatrix& op) const { op = gradients_[t]; }

PoissonEnergy::PoissonEnergy(Mesh mesh, Eigen::MatrixXd target_gradients)
    : GradientFieldEnergy(std::move(mesh), static_cast<int>(target_gradients.cols())), targets_(std::move(target_gradients)) {
  const Index rows = static_cast<Index>(mesh_.dimension()) * mesh_.element_count();
  if (targets_.rows() != rows)
    throw InvalidArgument("target gradients must be m|T| x d = " + std::to_string(rows) + " x d, got " +
                          std::to_string(targets_.rows()) + " x " + std::to_string(targets_.cols()));
  if (!targets_.allFinite()) throw InvalidArgument("target gradients contain NaN or Inf");
}

void PoissonEnergy::local_target(Index t, const Eigen::MatrixXd&, LocalMatrix& target) const {
  const int m = mesh_.dimension();
  target = targets_.middleRows(static_cast<Index>(m) * t, m);
}

}  // namespace sqe
