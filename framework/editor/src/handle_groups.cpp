#include "sqe/editor/handle_groups.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/LU>

#include "sqe/errors.h"
#include "sqe/io/handle_regions.h"

namespace sqe::editor {

Eigen::MatrixXd group_targets(const HandleGroup& group) {
  if (!group.moved || group.base.rows() == 0) return group.base;
  const Index d = group.base.cols();
  const Eigen::RowVectorXd centre = group.base.colwise().mean();
  const Eigen::MatrixXd rotation = group.motion.rotation.topLeftCorner(d, d);
  const Eigen::RowVectorXd shift = centre + group.motion.translation.head(d).transpose();
  return ((group.base.rowwise() - centre) * rotation.transpose()).rowwise() + shift;
}

void check_motion(const RigidMotion& motion, int dimension) {
  if (!motion.rotation.allFinite() || !motion.translation.allFinite())
    throw InvalidArgument("a handle motion has a non-finite entry");
  const double off = (motion.rotation.transpose() * motion.rotation - Eigen::Matrix3d::Identity()).norm();
  if (off > 1e-9 || motion.rotation.determinant() < 0)
    throw InvalidArgument("a handle motion's rotation is not a rotation (|R^T R - I| = " + std::to_string(off) +
                          ", det R = " + std::to_string(motion.rotation.determinant()) + ")");
  if (dimension == 2) {
    const bool in_plane = std::abs(motion.rotation(2, 2) - 1) < 1e-9 && motion.translation.z() == 0;
    if (!in_plane) throw InvalidArgument("a planar mesh's handles move in the plane: rotate about z, translate in x and y");
  }
}

HandleGroup rest_group(const Mesh& rest, std::vector<Index> vertices, bool moved, std::string source) {
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  if (vertices.empty()) throw InvalidArgument("a handle group needs at least one vertex");
  const Index n = rest.vertex_count();
  if (vertices.front() < 0 || vertices.back() >= n)
    throw InvalidArgument("handle vertex " + std::to_string(vertices.front() < 0 ? vertices.front() : vertices.back()) +
                          " is out of range (the mesh has " + std::to_string(n) + " vertices)");
  HandleGroup group;
  group.base.resize(static_cast<Index>(vertices.size()), rest.dimension());
  for (size_t i = 0; i < vertices.size(); ++i) group.base.row(static_cast<Index>(i)) = rest.vertices.row(vertices[i]);
  group.vertices = std::move(vertices);
  group.moved = moved;
  group.source = std::move(source);
  return group;
}

namespace {

/// `set` as a group: vertices sorted, positions with them.
HandleGroup group_of(const HandleSet& set, bool moved, std::string source) {
  std::vector<size_t> order(set.vertices.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return set.vertices[a] < set.vertices[b]; });
  HandleGroup group;
  group.base.resize(static_cast<Index>(order.size()), set.positions.cols());
  for (size_t i = 0; i < order.size(); ++i) {
    group.vertices.push_back(set.vertices[order[i]]);
    group.base.row(static_cast<Index>(i)) = set.positions.row(static_cast<Index>(order[i]));
  }
  group.moved = moved;
  group.source = std::move(source);
  return group;
}

/// The line without its comment and surrounding blanks.
std::string entry_of(const std::string& line) {
  std::string entry = line.substr(0, line.find('#'));
  const size_t first = entry.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return entry.substr(first, entry.find_last_not_of(" \t\r") - first + 1);
}

}  // namespace

HandleGroup parse_group(const std::string& line, const std::string& source, const Mesh& rest) {
  std::istringstream in(line);
  const HandleSet set = parse_handles(in, source, rest, rest.dimension());
  std::istringstream words(line);
  std::string first;
  words >> first;
  return group_of(set, !(first == "fixed" || first == "roi"), entry_of(line));
}

std::vector<HandleGroup> read_groups(const std::string& path, const Mesh& rest) {
  read_handles(path, rest);  // the whole file checked, with its messages
  std::ifstream in(path);
  std::vector<HandleGroup> groups;
  std::string line, explicit_lines;
  int number = 0;
  auto flush = [&] {
    if (explicit_lines.empty()) return;
    std::istringstream block(explicit_lines);
    groups.push_back(group_of(parse_handles(block, path, rest, rest.dimension()), true, "explicit lines of " + path));
    explicit_lines.clear();
  };
  while (std::getline(in, line)) {
    ++number;
    const std::string entry = entry_of(line);
    if (entry.empty()) continue;
    std::istringstream words(entry);
    std::string first;
    words >> first;
    if (is_region_keyword(first)) {
      flush();
      groups.push_back(parse_group(entry, path + ":" + std::to_string(number), rest));
    } else {
      explicit_lines += entry + "\n";
    }
  }
  flush();
  return groups;
}

size_t add_group(std::vector<HandleGroup>& groups, HandleGroup group) {
  std::vector<HandleGroup> kept;
  for (HandleGroup& old : groups) {
    HandleGroup left;
    left.moved = old.moved;
    left.motion = old.motion;
    left.source = old.source;
    std::vector<Index> rows;
    for (size_t i = 0; i < old.vertices.size(); ++i)
      if (!std::binary_search(group.vertices.begin(), group.vertices.end(), old.vertices[i])) {
        left.vertices.push_back(old.vertices[i]);
        rows.push_back(static_cast<Index>(i));
      }
    if (left.vertices.empty()) continue;
    if (left.vertices.size() == old.vertices.size()) {
      kept.push_back(std::move(old));
      continue;
    }
    // The rest of a group keeps its rigid motion about its old centre: its targets stay put.
    left.base.resize(static_cast<Index>(rows.size()), old.base.cols());
    const Eigen::MatrixXd targets = group_targets(old);
    for (size_t i = 0; i < rows.size(); ++i) left.base.row(static_cast<Index>(i)) = targets.row(rows[i]);
    left.motion = RigidMotion();
    kept.push_back(std::move(left));
  }
  kept.push_back(std::move(group));
  groups = std::move(kept);
  return groups.size() - 1;
}

HandleSet handle_set(const std::vector<HandleGroup>& groups, int dimension) {
  HandleSet set;
  Index count = 0;
  for (const HandleGroup& g : groups) count += static_cast<Index>(g.vertices.size());
  set.positions.resize(count, dimension);
  Index row = 0;
  for (const HandleGroup& g : groups) {
    const Eigen::MatrixXd targets = group_targets(g);
    for (size_t i = 0; i < g.vertices.size(); ++i) {
      set.vertices.push_back(g.vertices[i]);
      set.positions.row(row++) = targets.row(static_cast<Index>(i));
    }
  }
  return set;
}

}  // namespace sqe::editor
