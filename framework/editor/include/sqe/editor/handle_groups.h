#pragma once
// The handles of an editing session as groups: each a set of vertices picked together (a brush
// stroke, a box, a region line), fixed where they are or moved by one rigid motion about their
// centroid. The hard handles of the problem are the union of the groups, in group order.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sqe/handles.h"
#include "sqe/mesh.h"

namespace sqe::editor {

/// x -> rotation (x - centre) + centre + translation, centre the centroid of a group's base.
/// Planar meshes use the upper-left 2 x 2 block and the first two translation coordinates.
struct RigidMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

struct HandleGroup {
  std::vector<Index> vertices;  ///< increasing, distinct
  Eigen::MatrixXd base;         ///< |vertices| x d: positions before the motion (rest, or a region line's)
  bool moved = false;           ///< fixed groups stay at base whatever their motion
  RigidMotion motion;
  std::string source;           ///< how it was picked ("brush", "box", a region line), for the saved file
};

/// The positions of the group's vertices (|vertices| x d): base, or base under the motion when
/// the group is moved.
Eigen::MatrixXd group_targets(const HandleGroup& group);

/// Throws InvalidArgument when `motion` has a non-finite entry, its rotation is not a proper
/// rotation (|R^T R - I| > 1e-9 or det R < 0), or, for dimension 2, it leaves the plane (a
/// rotation not about z or a z translation).
void check_motion(const RigidMotion& motion, int dimension);

/// A group of `vertices` of `rest` at their rest positions. Sorts and removes repeats; throws
/// InvalidArgument for no vertex or one out of range.
HandleGroup rest_group(const Mesh& rest, std::vector<Index> vertices, bool moved, std::string source);

/// The group one line of a handle file selects (docs/handles.md): a region's vertices at the
/// line's positions, moved unless the line is `fixed` or `roi`; `source` names it in messages
/// ("SOURCE:1: ..."). Throws ParseError as read_handles.
HandleGroup parse_group(const std::string& line, const std::string& source, const Mesh& rest);

/// The groups of a handle file: one per region line, one for each run of explicit lines.
/// Throws ParseError "PATH:LINE: ..." as read_handles (it checks the whole file first).
std::vector<HandleGroup> read_groups(const std::string& path, const Mesh& rest);

/// Adds `group` to `groups`, taking its vertices out of the groups that had them (a group left
/// empty is dropped). Returns the index of the new group (the last).
size_t add_group(std::vector<HandleGroup>& groups, HandleGroup group);

/// The hard handles of `groups`: their vertices and targets, group after group.
HandleSet handle_set(const std::vector<HandleGroup>& groups, int dimension);

}  // namespace sqe::editor
