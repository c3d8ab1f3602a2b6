#pragma once
// Handles that move along paths over the time interval s in [0, 1] (continuous deformation,
// sec. 5.4): keyframed vertices (linear between keyframes) and rigidly moving vertex groups.
// The file format is read by sqe/io/handle_paths_io.h.
#include <Eigen/Core>
#include <vector>

#include "sqe/types.h"

namespace sqe {

/// One keyframe of a vertex: at `time` (in [0, 1]) it is at `position` (dimension entries).
struct Keyframe {
  double time = 0;
  Eigen::VectorXd position;
};

/// A vertex's keyframes, sorted by time, the first at time 0 (the rest position); linear between
/// keyframes, held still after the last one.
struct KeyframePath {
  Index vertex = 0;
  std::vector<Keyframe> keys;
};

/// A rigid motion of a vertex group over [0, 1]:
///   p(s) = c + R(s angle) (x0 - c) + s translation,
/// x0 a vertex's rest position, c the centre, R the rotation about `axis` (unit; in the plane the
/// rotation is counter-clockwise and the axis is +z).
struct RigidPath {
  std::vector<Index> vertices;
  Eigen::MatrixXd rest;  // |vertices| x dimension rest positions x0
  double angle = 0;      // radians, over the whole interval
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::VectorXd center;       // dimension
  Eigen::VectorXd translation;  // dimension
};

/// Every path of a run. handle_vertices() lists the handle vertices in a fixed order: the
/// keyframed vertices (file order), then each rigid group's vertices.
struct HandlePaths {
  int dimension = 2;
  std::vector<KeyframePath> keyframed;
  std::vector<RigidPath> rigid;

  std::vector<Index> handle_vertices() const;
  /// Positions of the handles at time s (clamped to [0, 1]).     |handles| x dimension
  Eigen::MatrixXd positions(double s) const;
  /// d/ds of the positions at time s: the keyframe segment [t_i, t_i+1) containing s (the last
  /// one at s = 1; zero after a path's last keyframe).           |handles| x dimension
  Eigen::MatrixXd velocities(double s) const;
  /// d/ds at time s of the motion on an interval [a, b] that no keyframe cuts (a <= s <= b):
  /// a keyframed vertex moves with the slope of the segment that holds (a + b) / 2, so a stage
  /// at a keyframe that ends the interval takes the segment ending there, not the next one.
  Eigen::MatrixXd velocities_within(double s, double a, double b) const;
  /// The keyframe times strictly inside (a, b), increasing, each once: where a time step must
  /// be split for its stages to see one segment each.
  std::vector<double> keyframe_times_inside(double a, double b) const;
};

}  // namespace sqe
