#include "sqe/handle_paths.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace sqe {
namespace {

/// Index of the keyframe segment [keys[i], keys[i+1]] that s lies in (right-continuous, the last
/// segment at its end); -1 when the path has a single keyframe or s is past the last one.
int segment(const KeyframePath& path, double s) {
  const auto& keys = path.keys;
  for (size_t i = 0; i + 1 < keys.size(); ++i)
    if (s < keys[i + 1].time || (i + 2 == keys.size() && s <= keys[i + 1].time)) return static_cast<int>(i);
  return -1;
}

/// R(angle) of a rigid path in its dimension, and its derivative d/dangle.
void rotation(const RigidPath& path, double angle, Eigen::MatrixXd& R, Eigen::MatrixXd& dR) {
  const int d = static_cast<int>(path.center.size());
  if (d == 2) {
    const double c = std::cos(angle), s = std::sin(angle);
    R = (Eigen::Matrix2d() << c, -s, s, c).finished();
    dR = (Eigen::Matrix2d() << -s, -c, c, -s).finished();
    return;
  }
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(angle, path.axis).toRotationMatrix();
  Eigen::Matrix3d K;  // cross-product matrix of the axis: dR/dangle = K R
  K << 0, -path.axis.z(), path.axis.y(), path.axis.z(), 0, -path.axis.x(), -path.axis.y(), path.axis.x(), 0;
  R = rotation;
  dR = K * rotation;
}

}  // namespace

std::vector<Index> HandlePaths::handle_vertices() const {
  std::vector<Index> vertices;
  for (const auto& path : keyframed) vertices.push_back(path.vertex);
  for (const auto& group : rigid) vertices.insert(vertices.end(), group.vertices.begin(), group.vertices.end());
  return vertices;
}

Eigen::MatrixXd HandlePaths::positions(double s) const {
  s = std::clamp(s, 0.0, 1.0);
  Eigen::MatrixXd result(static_cast<Index>(handle_vertices().size()), dimension);
  Index row = 0;
  for (const auto& path : keyframed) {
    const int i = segment(path, s);
    if (i < 0) {
      result.row(row++) = path.keys.back().position.transpose();
      continue;
    }
    const Keyframe &a = path.keys[i], &b = path.keys[i + 1];
    const double w = (s - a.time) / (b.time - a.time);
    result.row(row++) = ((1 - w) * a.position + w * b.position).transpose();
  }
  for (const auto& group : rigid) {
    Eigen::MatrixXd R, dR;
    rotation(group, s * group.angle, R, dR);
    for (Index v = 0; v < group.rest.rows(); ++v)
      result.row(row++) =
          (group.center + R * (group.rest.row(v).transpose() - group.center) + s * group.translation).transpose();
  }
  return result;
}

Eigen::MatrixXd HandlePaths::velocities(double s) const { return velocities_within(s, s, s); }

std::vector<double> HandlePaths::keyframe_times_inside(double a, double b) const {
  std::vector<double> times;
  for (const auto& path : keyframed)
    for (const Keyframe& key : path.keys)
      if (key.time > a && key.time < b) times.push_back(key.time);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

Eigen::MatrixXd HandlePaths::velocities_within(double s, double a, double b) const {
  s = std::clamp(s, 0.0, 1.0);
  const double within = std::clamp(0.5 * (a + b), 0.0, 1.0);
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(static_cast<Index>(handle_vertices().size()), dimension);
  Index row = 0;
  for (const auto& path : keyframed) {
    const int i = segment(path, within);
    if (i >= 0) {
      const Keyframe &a = path.keys[i], &b = path.keys[i + 1];
      result.row(row) = ((b.position - a.position) / (b.time - a.time)).transpose();
    }
    ++row;
  }
  for (const auto& group : rigid) {
    Eigen::MatrixXd R, dR;
    rotation(group, s * group.angle, R, dR);
    for (Index v = 0; v < group.rest.rows(); ++v)
      result.row(row++) = (group.angle * dR * (group.rest.row(v).transpose() - group.center) + group.translation).transpose();
  }
  return result;
}

}  // namespace sqe
