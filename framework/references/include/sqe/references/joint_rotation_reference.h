#pragma once
// The energy a local/global ARAP iteration minimises, with its rotations as unknowns:
//   J(u, R) = ||E u - T(R)||^2_{W_n} (+ the soft penalty),  T(R)_t = M_t R_t,
// one rotation R_t per element (an angle in the plane, a rotation vector in 3D) and M_t the
// element's target frame: the identity (planar ARAP, tets), the tangent projector P_t = I - n_t n_t^T
// (per-triangle surface ARAP). Minimised with Ceres over u and R together, this is the
// reference of the coupled local step (docs/local-global.md): the paper's iteration does not end
// at a stationary point of J for beta > 0; the coupled one does.
#include <Eigen/Core>

#include "sqe/references/ceres_minimizer.h"

namespace sqe {

/// What the joint minimisation found: ReferenceResult (energy = J + soft penalty at the end)
/// and the targets T(R) at the end, n |T| x d (the layout of EnergyMinimizer::targets).
struct JointRotationReference {
  ReferenceResult result;
  Eigen::MatrixXd targets;
};

/// Minimises J over u and R with Ceres, starting from positions `start` (|V| x d; hard rows are
/// replaced by their targets) and targets `start_targets` (n |T| x d, each M_t R_t for a
/// rotation R_t; the rotation is read back from it). `energy`: per-coordinate, piecewise
/// constant, n = d (planar ARAP, SurfaceArapEnergy, VolumeArapEnergy); its local operator gives
/// F_t = E_t U_t. Other arguments as minimize_with_ceres. Throws InvalidArgument for another kind
/// of energy, bad shapes or NaN, or what minimize_with_ceres refuses.
JointRotationReference minimize_joint_rotations_with_ceres(const Energy& energy, const SmoothingNorm& norm,
                                                           const VertexConstraints& constraints,
                                                           const Eigen::MatrixXd& hard_positions,
                                                           const Eigen::MatrixXd& soft_positions,
                                                           const Eigen::MatrixXd& start,
                                                           const Eigen::MatrixXd& start_targets,
                                                           const CeresOptions& options = {});

}  // namespace sqe
