#include "sqe/io/handle_paths_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "sqe/errors.h"
#include "sqe/io/input_file.h"
#include "sqe/io/text_tokenizer.h"

namespace sqe {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The largest turn of a rigid path, in degrees: far more turns than any flow's steps follow, and
/// small enough that angle times radius stays a number.
constexpr double kMaxRigidDegrees = 1e9;

std::string coordinates_text(const Eigen::VectorXd& p) {
  std::string text;
  for (Index a = 0; a < p.size(); ++a) text += (a ? " " : "") + std::to_string(p(a));
  return text;
}

/// "0-9,15" -> 0..9, 15. Fails on an empty item, a reversed range or an index out of range.
std::vector<Index> vertex_list(const TextTokenizer& tokens, const std::string& text, Index vertex_count) {
  std::vector<Index> vertices;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    if (item.empty()) tokens.fail("empty item in the vertex list '" + text + "'");
    const size_t dash = item.find('-', 1);
    const long long first = tokens.integer(item.substr(0, dash), 0, vertex_count - 1, "vertex index");
    const long long last =
        dash == std::string::npos ? first : tokens.integer(item.substr(dash + 1), 0, vertex_count - 1, "vertex index");
    if (last < first) tokens.fail("reversed range '" + item + "' in the vertex list");
    for (long long v = first; v <= last; ++v) vertices.push_back(static_cast<Index>(v));
    start = comma + 1;
  }
  return vertices;
}

class PathReader {
 public:
  PathReader(TextTokenizer& tokens, const Mesh& rest) : tokens_(tokens), rest_(rest), d_(rest.dimension()) {}

  void line(const std::vector<std::string>& fields) {
    if (fields[0] == "rigid")
      rigid(fields);
    else
      keyframe(fields);
  }

  HandlePaths finish() {
    check_keyframe_speeds();
    HandlePaths paths;
    paths.dimension = d_;
    for (auto& [vertex, keys] : keys_) {
      KeyframePath path;
      path.vertex = vertex;
      path.keys.reserve(keys.size() + 1);
      if (keys.begin()->first > 0.0) path.keys.push_back({0.0, rest_.vertices.row(vertex).transpose()});
      for (auto& [time, position] : keys) path.keys.push_back({time, position});
      paths.keyframed.push_back(std::move(path));
    }
    // Keyframed vertices in the order of their first line.
    std::sort(paths.keyframed.begin(), paths.keyframed.end(),
              [&](const KeyframePath& a, const KeyframePath& b) { return line_of_.at(a.vertex) < line_of_.at(b.vertex); });
    paths.rigid = std::move(rigid_);
    return paths;
  }

 private:
  void claim(Index vertex, bool keyframed) {
    const auto found = line_of_.find(vertex);
    if (found == line_of_.end()) {
      line_of_[vertex] = tokens_.line();
      keyframed_[vertex] = keyframed;
      return;
    }
    if (keyframed && keyframed_[vertex]) return;  // another keyframe of the same path
    tokens_.fail("conflicting paths: vertex " + std::to_string(vertex) + " already has a path on line " +
                 std::to_string(found->second));
  }

  void keyframe(const std::vector<std::string>& f) {
    if (static_cast<int>(f.size()) != 2 + d_)
      tokens_.fail("expected 'time index x y" + std::string(d_ == 3 ? " z" : "") + "' or 'rigid ...', got " +
                   std::to_string(f.size()) + " fields");
    const double time = tokens_.finite_double(f[0], "time");
    if (time < 0.0 || time > 1.0) tokens_.fail("time " + f[0] + " is outside [0, 1]");
    const Index vertex = static_cast<Index>(tokens_.integer(f[1], 0, rest_.vertex_count() - 1, "vertex index"));
    Eigen::VectorXd p(d_);
    for (int a = 0; a < d_; ++a) p(a) = tokens_.finite_double(f[2 + a], "coordinate");
    claim(vertex, true);
    if (time == 0.0) {
      const Eigen::VectorXd x0 = rest_.vertices.row(vertex).transpose();
      const double tolerance = 1e-9 * std::max(bounding_box_diagonal(rest_.vertices), 1e-300);
      if ((p - x0).norm() > tolerance)
        tokens_.fail("the keyframe at time 0 of vertex " + f[1] + " is (" + coordinates_text(p) +
                     "), not its rest position (" + coordinates_text(x0) + "): paths start at the rest shape");
    }
    auto& keys = keys_[vertex];
    auto& lines = key_lines_[vertex];
    if (lines.count(time))
      tokens_.fail("vertex " + f[1] + " has two keyframes at time " + f[0] + " (the other on line " +
                   std::to_string(lines[time]) + ")");
    lines[time] = tokens_.line();
    keys[time] = p;
  }

  /// Fails unless every position and velocity the motion of `group` gives over s in [0, 1] is
  /// finite: bounded by |center| + |translation| + radius and |angle| radius + |translation|.
  void check_in_range(const RigidPath& group) const {
    double radius = 0;
    for (Index v = 0; v < group.rest.rows(); ++v)
      radius = std::max(radius, (group.rest.row(v).transpose() - group.center).stableNorm());
    const double reach = group.center.stableNorm() + group.translation.stableNorm() + radius;
    const double speed = std::abs(group.angle) * radius + group.translation.stableNorm();
    if (!std::isfinite(reach) || !std::isfinite(speed))
      tokens_.fail("the rigid motion moves its vertices out of range (positions or velocities are not finite)");
  }

  /// Fails, naming the keyframe's line, unless the velocity of every segment of every keyframed
  /// path is finite (two finite keyframes can still be too far apart).
  void check_keyframe_speeds() const {
    for (const auto& [vertex, keys] : keys_) {
      double previous_time = 0.0;
      Eigen::VectorXd previous = rest_.vertices.row(vertex).transpose();
      for (const auto& [time, position] : keys) {
        if (time > previous_time && !((position - previous) / (time - previous_time)).allFinite())
          throw ParseError(tokens_.path() + ":" + std::to_string(key_lines_.at(vertex).at(time)) +
                           ": the path of vertex " + std::to_string(vertex) +
                           " moves too fast to represent (its velocity is not finite)");
        previous_time = time;
        previous = position;
      }
    }
  }

  /// The next `count` numbers after keyword f[i] (i is moved past them).
  Eigen::VectorXd numbers(const std::vector<std::string>& f, size_t& i, int count) {
    const std::string keyword = f[i++];
    if (i + count > f.size())
      tokens_.fail("'" + keyword + "' needs " + std::to_string(count) + " number" + (count > 1 ? "s" : ""));
    Eigen::VectorXd values(count);
    for (int a = 0; a < count; ++a) values(a) = tokens_.finite_double(f[i++], keyword + " value");
    return values;
  }

  void rigid(const std::vector<std::string>& f) {
    if (f.size() < 2) tokens_.fail("'rigid' needs a vertex list, e.g. 'rigid 0-9,15 angle 90'");
    RigidPath group;
    group.vertices = vertex_list(tokens_, f[1], rest_.vertex_count());
    std::vector<Index> sorted = group.vertices;
    std::sort(sorted.begin(), sorted.end());
    const auto repeat = std::adjacent_find(sorted.begin(), sorted.end());
    if (repeat != sorted.end()) tokens_.fail("vertex " + std::to_string(*repeat) + " is listed twice in the group");
    for (Index v : group.vertices) claim(v, false);
    group.rest.resize(static_cast<Index>(group.vertices.size()), d_);
    for (size_t v = 0; v < group.vertices.size(); ++v)
      group.rest.row(static_cast<Index>(v)) = rest_.vertices.row(group.vertices[v]);
    group.center = group.rest.colwise().mean().transpose();
    group.translation = Eigen::VectorXd::Zero(d_);
    std::map<std::string, bool> seen;
    for (size_t i = 2; i < f.size();) {
      const std::string& keyword = f[i];
      if (keyword != "angle" && keyword != "axis" && keyword != "about" && keyword != "translate")
        tokens_.fail("unknown rigid keyword '" + keyword + "' (known: angle, axis, about, translate)");
      if (seen[keyword]) tokens_.fail("'" + keyword + "' is given twice");
      seen[keyword] = true;
      if (keyword == "angle") {
        const double degrees = numbers(f, i, 1)(0);
        if (std::abs(degrees) > kMaxRigidDegrees)
          tokens_.fail("angle " + f[i - 1] + " is more than the 1e9 degrees a rigid path may turn");
        group.angle = degrees * kPi / 180.0;
      } else if (keyword == "axis") {
        if (d_ == 2) tokens_.fail("'axis' is for tet meshes: planar rigid motions rotate about +z");
        const Eigen::Vector3d axis = numbers(f, i, 3);
        if (!(axis.stableNorm() > 1e-12)) tokens_.fail("the rotation axis has zero length");
        group.axis = axis.stableNormalized();  // no overflow for huge components
      } else if (keyword == "about") {
        group.center = numbers(f, i, d_);
      } else {
        group.translation = numbers(f, i, d_);
      }
    }
    check_in_range(group);
    rigid_.push_back(std::move(group));
  }

  TextTokenizer& tokens_;
  const Mesh& rest_;
  int d_;
  std::map<Index, std::map<double, Eigen::VectorXd>> keys_;  // vertex -> time -> position
  std::map<Index, std::map<double, long>> key_lines_;
  std::map<Index, long> line_of_;  // first line of each handle vertex
  std::map<Index, bool> keyframed_;
  std::vector<RigidPath> rigid_;
};

}  // namespace

HandlePaths read_handle_paths(const std::string& path, const Mesh& rest) {
  std::ifstream in = open_input_file(path, "handle path");
  if (rest.dimension() != 2 && rest.dimension() != 3) throw ParseError(path + ": the mesh must be 2D or 3D");
  TextTokenizer tokens(in, path);
  PathReader reader(tokens, rest);
  std::vector<std::string> fields;
  bool any = false;
  while (tokens.next_line(fields)) {
    reader.line(fields);
    any = true;
  }
  if (!any) throw ParseError(path + ": no handle paths in file");
  return reader.finish();
}

}  // namespace sqe
