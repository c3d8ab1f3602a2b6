#include "sqe/references/joint_rotation_reference.h"

#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/rotation.h>

#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "sqe/errors.h"

namespace sqe {
namespace {

template <class T>
using Small = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;

/// R of a rotation block: an angle (d = 2) or a rotation vector (d = 3).
template <class T>
Small<T> rotation_of(const T* block, int d) {
  Small<T> R(d, d);
  if (d == 2) {
    using std::cos;
    using std::sin;
    R << cos(block[0]), -sin(block[0]), sin(block[0]), cos(block[0]);
  } else {
    T m[9];
    ceres::AngleAxisToRotationMatrix(block, ceres::ColumnMajorAdapter3x3(m));
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) R(a, c) = m[3 * c + a];
  }
  return R;
}

/// What one element contributes to a residual: F_t = op U_t from its vertex blocks and
/// M_t R_t from its rotation block.
struct ElementPart {
  LocalMatrix op;          // n x k
  Eigen::Matrix3d frame;   // M_t (top-left n x n)
  std::vector<int> slots;  // the parameter block of the element's j-th vertex
  int rotation_slot = 0;
  template <class T>
  Small<T> residual(T const* const* blocks, int d) const {
    const int n = static_cast<int>(op.rows());
    Small<T> F = Small<T>::Zero(n, d);
    for (int j = 0; j < op.cols(); ++j)
      for (int c = 0; c < d; ++c)
        for (int a = 0; a < n; ++a) F(a, c) += op(a, j) * blocks[slots[static_cast<size_t>(j)]][c];
    const Small<T> R = rotation_of(blocks[rotation_slot], d);
    return F - frame.topLeftCorner(n, n).cast<T>() * R;
  }
};

/// sqrt((1-beta) A_t) (F_t - M_t R_t) with one part, sqrt(beta B_e) of the difference with two.
struct JointCost {
  std::vector<ElementPart> parts;
  double weight = 1;
  int d = 2;
  template <class T>
  bool operator()(T const* const* blocks, T* out) const {
    Small<T> r = parts[0].residual(blocks, d);
    if (parts.size() == 2) r -= parts[1].residual(blocks, d);
    for (int c = 0; c < r.cols(); ++c)
      for (int a = 0; a < r.rows(); ++a) out[r.rows() * c + a] = weight * r(a, c);
    return true;
  }
};

struct SoftCost {
  double weight = 1;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  int d = 2;
  template <class T>
  bool operator()(T const* const* blocks, T* out) const {
    for (int c = 0; c < d; ++c) out[c] = weight * (blocks[0][c] - target(c));
    return true;
  }
};

/// The rotation R with M R = target (M the identity or a tangent projector P = I - n n^T: then
/// R = P R + n v^T with v the unit null vector of P R, signed for det R = +1).
Eigen::Matrix3d rotation_from_target(const Eigen::Matrix3d& target, const Eigen::Vector3d* normal) {
  if (!normal) return target;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d candidate = target.row(i).transpose().cross(target.row((i + 1) % 3).transpose());
    if (candidate.norm() > v.norm()) v = candidate;
  }
  v.normalize();
  Eigen::Matrix3d R = target + *normal * v.transpose();
  if (R.determinant() < 0) R = target - *normal * v.transpose();
  return R;
}

}  // namespace

JointRotationReference minimize_joint_rotations_with_ceres(const Energy& energy, const SmoothingNorm& norm,
                                                           const VertexConstraints& constraints,
                                                           const Eigen::MatrixXd& hard_positions,
                                                           const Eigen::MatrixXd& soft_positions,
                                                           const Eigen::MatrixXd& start,
                                                           const Eigen::MatrixXd& start_targets,
                                                           const CeresOptions& options) {
  const Mesh& mesh = energy.mesh();
  const int d = energy.coordinates(), n = energy.components(), k = mesh.simplex_size();
  if (energy.form() != EnergyForm::per_coordinate || energy.discretization() != Discretization::piecewise_constant ||
      n != d || (d != 2 && d != 3))
    throw InvalidArgument("the joint rotation reference needs a per-coordinate, per-element energy with n = d = 2 or 3 "
                          "(planar, surface or tet ARAP)");
  const bool surface = d == 3 && k == 3;
  detail::check_reference_inputs(mesh, d, norm, constraints, hard_positions, soft_positions, start, options);
  if (start_targets.rows() != n * mesh.element_count() || start_targets.cols() != d)
    throw InvalidArgument("start_targets must be n |T| x d");
  if (!start_targets.allFinite()) throw InvalidArgument("start_targets has a NaN or infinite entry");

  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = start;
  for (size_t h = 0; h < constraints.hard_vertices.size(); ++h)
    x.row(constraints.hard_vertices[h]) = hard_positions.row(static_cast<Index>(h));
  const int rotation_size = d == 2 ? 1 : 3;
  std::vector<double> rotations(static_cast<size_t>(rotation_size * mesh.element_count()));
  std::vector<Eigen::Matrix3d> frames(static_cast<size_t>(mesh.element_count()), Eigen::Matrix3d::Identity());
  std::vector<Eigen::Vector3d> normals(surface ? frames.size() : 0);
  for (Index t = 0; t < mesh.element_count(); ++t) {
    double* rotation = rotations.data() + rotation_size * t;
    if (d == 2) {
      rotation[0] = std::atan2(start_targets(2 * t + 1, 0), start_targets(2 * t, 0));
      continue;
    }
    const Eigen::Matrix3d target = start_targets.middleRows(3 * t, 3);
    if (surface) {
      const Eigen::Vector3d a = mesh.vertices.row(mesh.elements(t, 0)).transpose(),
                            b = mesh.vertices.row(mesh.elements(t, 1)).transpose(),
                            c = mesh.vertices.row(mesh.elements(t, 2)).transpose();
      normals[static_cast<size_t>(t)] = (b - a).cross(c - a).normalized();
      frames[static_cast<size_t>(t)] -= normals[static_cast<size_t>(t)] * normals[static_cast<size_t>(t)].transpose();
    }
    const Eigen::Matrix3d R = rotation_from_target(target, surface ? &normals[static_cast<size_t>(t)] : nullptr);
    ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(R.data()), rotation);
  }

  ceres::Problem problem;
  auto vertex_block = [&](Index v) { return x.data() + d * v; };
  auto rotation_block = [&](Index t) { return rotations.data() + rotation_size * t; };
  // One element's part with its vertices appended to `blocks` (shared vertices once).
  auto part_of = [&](Index t, std::vector<double*>& blocks) {
    ElementPart part;
    energy.local_operator(t, part.op);
    part.frame = frames[static_cast<size_t>(t)];
    for (int j = 0; j < k; ++j) {
      double* block = vertex_block(mesh.elements(t, j));
      int slot = -1;
      for (size_t s = 0; s < blocks.size(); ++s)
        if (blocks[s] == block) slot = static_cast<int>(s);
      if (slot < 0) {
        slot = static_cast<int>(blocks.size());
        blocks.push_back(block);
      }
      part.slots.push_back(slot);
    }
    return part;
  };
  auto add = [&](JointCost* cost, const std::vector<double*>& blocks, const std::vector<int>& sizes) {
    auto* function = new ceres::DynamicAutoDiffCostFunction<JointCost, 4>(cost);
    for (const int size : sizes) function->AddParameterBlock(size);
    function->SetNumResiduals(n * d);
    problem.AddResidualBlock(function, nullptr, blocks);
  };
  const double beta = norm.beta();
  const Eigen::VectorXd& A = norm.element_weights();
  for (Index t = 0; t < mesh.element_count(); ++t) {
    auto* cost = new JointCost();
    cost->d = d;
    cost->weight = std::sqrt((1.0 - beta) * A(t));
    std::vector<double*> blocks;
    cost->parts.push_back(part_of(t, blocks));
    std::vector<int> sizes(blocks.size(), d);
    cost->parts[0].rotation_slot = static_cast<int>(blocks.size());
    blocks.push_back(rotation_block(t));
    sizes.push_back(rotation_size);
    add(cost, blocks, sizes);
  }
  if (beta > 0) {
    const InteriorFacets& facets = norm.facets();
    const Eigen::VectorXd& B = norm.facet_weights();
    for (Index e = 0; e < facets.count(); ++e) {
      auto* cost = new JointCost();
      cost->d = d;
      cost->weight = std::sqrt(beta * B(e));
      std::vector<double*> blocks;
      cost->parts.push_back(part_of(facets.left(e), blocks));
      cost->parts.push_back(part_of(facets.right(e), blocks));
      std::vector<int> sizes(blocks.size(), d);
      cost->parts[0].rotation_slot = static_cast<int>(blocks.size());
      cost->parts[1].rotation_slot = static_cast<int>(blocks.size()) + 1;
      blocks.push_back(rotation_block(facets.left(e)));
      blocks.push_back(rotation_block(facets.right(e)));
      sizes.push_back(rotation_size);
      sizes.push_back(rotation_size);
      add(cost, blocks, sizes);
    }
  }
  for (size_t s = 0; s < constraints.soft_vertices.size(); ++s) {
    auto* cost = new SoftCost();
    cost->d = d;
    cost->weight = std::sqrt(constraints.soft_weights[s]);
    cost->target.head(d) = soft_positions.row(static_cast<Index>(s)).transpose();
    auto* function = new ceres::DynamicAutoDiffCostFunction<SoftCost, 4>(cost);
    function->AddParameterBlock(d);
    function->SetNumResiduals(d);
    problem.AddResidualBlock(function, nullptr, std::vector<double*>{vertex_block(constraints.soft_vertices[s])});
  }
  for (const Index v : constraints.hard_vertices)
    if (problem.HasParameterBlock(vertex_block(v))) problem.SetParameterBlockConstant(vertex_block(v));

  JointRotationReference out;
  out.result = detail::solve_reference(problem, options, x);
  out.targets.resize(n * mesh.element_count(), d);
  for (Index t = 0; t < mesh.element_count(); ++t)
    out.targets.middleRows(n * t, n) =
        frames[static_cast<size_t>(t)].topLeftCorner(n, n) * rotation_of(rotation_block(t), d);
  return out;
}

}  // namespace sqe
