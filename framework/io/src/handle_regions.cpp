#include "sqe/io/handle_regions.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>

#include "sqe/boundary_surface.h"
#include "sqe/errors.h"
#include "sqe/io/input_file.h"
#include "sqe/io/text_tokenizer.h"
#include "sqe/topology.h"

namespace sqe {
namespace {

using Tokens = std::vector<std::string>;

std::string join(const Tokens& tokens, size_t begin, size_t end) {
  std::string text;
  for (size_t i = begin; i < end; ++i) text += (i > begin ? " " : "") + tokens[i];
  return text;
}

std::string coordinate_names(const char* stem, int dimension, const char* suffix = "") {
  const char* axes[] = {"x", "y", "z"};
  std::string text;
  for (int a = 0; a < dimension; ++a) text += (a ? " " : "") + std::string(stem) + axes[a] + suffix;
  return text;
}

/// One handle file being read: the mesh, the constraints so far, and where each came from.
class HandleReader {
 public:
  HandleReader(const std::string& source, const Mesh& rest, int dimension)
      : source_(source), rest_(rest), dimension_(dimension), line_of_(static_cast<size_t>(rest.vertex_count()), 0) {
    if (dimension != 2 && dimension != 3) throw InvalidArgument("handle positions have 2 or 3 coordinates, got " + std::to_string(dimension));
  }

  void read_line(const Tokens& t, long line) {
    line_ = line;
    if (t[0] == "fixed" || t[0] == "roi") {
      const std::vector<Index> selected = select(t, 1, t.size());
      if (t[0] == "fixed") {
        check_proper(selected);
        for (Index v : selected) add(v, rest_row(v));
      } else {
        read_roi(selected);
      }
    } else if (t[0] == "moved") {
      size_t verb = 1;
      while (verb < t.size() && t[verb] != "translate" && t[verb] != "rotate") ++verb;
      if (verb == t.size()) fail("expected 'moved REGION translate ...' or 'moved REGION rotate ...'");
      const std::vector<Index> selected = select(t, 1, verb);
      check_proper(selected);
      const auto move = motion(t, verb);
      for (Index v : selected) add(v, move(rest_row(v)));
    } else {
      read_explicit(t);
    }
  }

  HandleSet finish() {
    if (rows_.empty()) throw ParseError(source_ + ": no handles in file");
    HandleSet handles;
    handles.vertices = vertices_;
    handles.positions.resize(static_cast<Index>(rows_.size()), dimension_);
    for (size_t h = 0; h < rows_.size(); ++h) handles.positions.row(static_cast<Index>(h)) = rows_[h].transpose();
    return handles;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ParseError(source_ + ":" + std::to_string(line_) + ": " + shortened(what));
  }

  double number(const std::string& token, const std::string& what) const {
    double value = 0;
    if (!parse_double(token, value)) fail("malformed " + what + " '" + token + "'");
    if (!std::isfinite(value)) fail("non-finite " + what + " '" + token + "'");
    return value;
  }

  /// Rest positions seen in handle coordinates: the first `dimension_` columns; region lines need
  /// the dropped columns to be zero (a planar mesh lifted to z = 0), or they would mean nothing.
  const Eigen::MatrixXd& points() {
    if (points_.size() == 0 && rest_.vertex_count() > 0) {
      if (rest_.dimension() < dimension_)
        fail("region lines need a mesh with " + std::to_string(dimension_) + " coordinates, this one has " +
             std::to_string(rest_.dimension()));
      if (rest_.dimension() > dimension_ && !rest_.vertices.rightCols(rest_.dimension() - dimension_).isZero(0))
        fail("region lines give rest positions, but this file needs " + std::to_string(dimension_) +
             "-dimensional positions for a " + std::to_string(rest_.dimension()) +
             "-dimensional mesh (pins of a surface are uv): list them as 'index u v'");
      points_ = rest_.vertices.leftCols(dimension_);
      tolerance_ = 1e-9 * bounding_box_diagonal(points_);
    }
    return points_;
  }

  Eigen::VectorXd rest_row(Index v) { return points().row(v).transpose(); }

  std::vector<double> numbers(const Tokens& t, size_t begin, size_t end, size_t count, const std::string& what,
                              const std::string& names) const {
    if (end - begin != count)
      fail(what + " needs " + std::to_string(count) + " numbers '" + names + "' on a " + std::to_string(dimension_) +
           "-dimensional mesh, got " + std::to_string(end - begin) + (end > begin ? " ('" + join(t, begin, end) + "')" : ""));
    std::vector<double> values;
    for (size_t i = begin; i < end; ++i) values.push_back(number(t[i], what + " number"));
    return values;
  }

  /// The vertices the region t[begin, end) selects, increasing.
  std::vector<Index> select(const Tokens& t, size_t begin, size_t end) {
    if (begin == end) fail("'" + t[0] + "' needs a region: box, sphere or boundary");
    const std::string& kind = t[begin];
    const size_t d = static_cast<size_t>(dimension_);
    std::vector<Index> selected;
    if (kind == "box") {
      const auto c = numbers(t, begin + 1, end, 2 * d, "box", coordinate_names("", dimension_, "0") + " " +
                                                              coordinate_names("", dimension_, "1"));
      for (size_t a = 0; a < d; ++a)
        if (c[a] > c[d + a])
          fail("box corner " + coordinate_names("", dimension_, "0").substr(3 * a, 2) + " = " + t[begin + 1 + a] +
               " is greater than " + coordinate_names("", dimension_, "1").substr(3 * a, 2) + " = " + t[begin + 1 + d + a]);
      const Eigen::MatrixXd& p = points();
      for (Index v = 0; v < p.rows(); ++v) {
        bool inside = true;
        for (size_t a = 0; a < d; ++a) {
          const double x = p(v, static_cast<Index>(a));
          inside = inside && x >= c[a] - tolerance_ && x <= c[d + a] + tolerance_;
        }
        if (inside) selected.push_back(v);
      }
    } else if (kind == "sphere") {
      const auto c = numbers(t, begin + 1, end, d + 1, "sphere", coordinate_names("c", dimension_) + " r");
      if (!(c[d] > 0)) fail("sphere radius must be > 0, got " + t[begin + 1 + d]);
      const Eigen::MatrixXd& p = points();
      const Eigen::Map<const Eigen::RowVectorXd> centre(c.data(), static_cast<Index>(d));
      for (Index v = 0; v < p.rows(); ++v)
        if ((p.row(v) - centre).norm() <= c[d] + tolerance_) selected.push_back(v);
    } else if (kind == "boundary") {
      selected = boundary(t, begin + 1, end);
    } else {
      fail("unknown region '" + kind + "' (box, sphere or boundary)");
    }
    if (selected.empty()) fail("region '" + join(t, begin, end) + "' selects no vertex");
    return selected;
  }

  std::vector<Index> boundary(const Tokens& t, size_t begin, size_t end) {
    points();  // the same dimension rule as the other regions
    const bool loop = end - begin == 2 && t[begin] == "loop";
    if (begin != end && !loop) fail("expected 'boundary' or 'boundary loop K', got 'boundary " + join(t, begin, end) + "'");
    std::vector<Index> selected;
    if (rest_.is_tetrahedral()) {
      if (loop) fail("'boundary loop K' needs a triangle mesh; a tet mesh's boundary is a closed surface: use 'boundary'");
      const BoundarySurface surface = boundary_surface(rest_);
      selected.assign(surface.vertex.data(), surface.vertex.data() + surface.vertex.size());
    } else {
      const std::vector<std::vector<Index>> loops = boundary_loops(rest_);
      if (loop) {
        long long k = 0;
        if (!parse_integer(t[begin + 1], 0, 1LL << 40, k)) fail("boundary loop '" + t[begin + 1] + "' is not an integer >= 0");
        if (k >= static_cast<long long>(loops.size()))
          fail("boundary loop " + t[begin + 1] + " out of range: the mesh has " + std::to_string(loops.size()) +
               " boundary loop(s), numbered from 0");
        selected = loops[static_cast<size_t>(k)];
      } else {
        for (const auto& l : loops) selected.insert(selected.end(), l.begin(), l.end());
      }
    }
    std::sort(selected.begin(), selected.end());
    selected.erase(std::unique(selected.begin(), selected.end()), selected.end());
    return selected;
  }

  void check_proper(const std::vector<Index>& selected) const {
    if (static_cast<Index>(selected.size()) == rest_.vertex_count())
      fail("region selects all " + std::to_string(selected.size()) + " vertices (nothing would be left to deform)");
  }

  void read_roi(const std::vector<Index>& inside) {
    if (roi_line_) fail("only one roi line per file (the first is on line " + std::to_string(roi_line_) + ")");
    roi_line_ = line_;
    std::vector<bool> in(static_cast<size_t>(rest_.vertex_count()), false);
    for (Index v : inside) in[static_cast<size_t>(v)] = true;
    if (static_cast<Index>(inside.size()) == rest_.vertex_count()) fail("roi selects every vertex, so it fixes none");
    for (Index v = 0; v < rest_.vertex_count(); ++v)
      if (!in[static_cast<size_t>(v)]) add(v, rest_row(v));
  }

  /// The rigid motion of 'translate ...' or 'rotate ...' starting at t[verb].
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> motion(const Tokens& t, size_t verb) {
    const size_t d = static_cast<size_t>(dimension_);
    if (t[verb] == "translate") {
      const auto c = numbers(t, verb + 1, t.size(), d, "translate", coordinate_names("d", dimension_));
      const Eigen::VectorXd shift = Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Index>(d));
      return [shift](const Eigen::VectorXd& p) -> Eigen::VectorXd { return p + shift; };
    }
    // rotate DEGREES [axis AX AY AZ] about CX CY [CZ]
    if (verb + 1 >= t.size()) fail("rotate needs 'rotate DEGREES " + std::string(d == 3 ? "[axis ax ay az] " : "") + "about " + coordinate_names("c", dimension_) + "'");
    const double degrees = number(t[verb + 1], "rotation angle");
    size_t at = verb + 2;
    Eigen::Vector3d axis(0, 0, 1);
    if (at < t.size() && t[at] == "axis") {
      if (d == 2) fail("'axis' applies to 3D meshes (a 2D rotation turns about a point)");
      size_t about = at + 1;
      while (about < t.size() && t[about] != "about") ++about;
      const auto a = numbers(t, at + 1, about, 3, "axis", "ax ay az");
      axis = Eigen::Vector3d(a[0], a[1], a[2]);
      if (!(axis.stableNorm() > 0)) fail("rotation axis must not be zero");
      axis = axis.stableNormalized();  // no overflow for huge components
      at = about;
    }
    if (at >= t.size() || t[at] != "about")
      fail("expected 'about " + coordinate_names("c", dimension_) + "' after the rotation angle" +
           (at < t.size() ? ", got '" + t[at] + "'" : ""));
    const auto c = numbers(t, at + 1, t.size(), d, "about", coordinate_names("c", dimension_));
    const Eigen::VectorXd centre = Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Index>(d));
    // Quarter turns get exact cosines and sines, so "rotate 90" moves grid points onto grid points.
    // The angle is reduced first (exactly), so a huge one stays an angle and not inf.
    const double reduced = std::fmod(degrees, 360.0);
    double cosine = std::cos(reduced * M_PI / 180), sine = std::sin(reduced * M_PI / 180);
    double turn = reduced;
    if (turn < 0) turn += 360;
    if (turn == 0) cosine = 1, sine = 0;
    if (turn == 90) cosine = 0, sine = 1;
    if (turn == 180) cosine = -1, sine = 0;
    if (turn == 270) cosine = 0, sine = -1;
    Eigen::MatrixXd rotation(d, d);
    if (d == 2) {
      rotation << cosine, -sine, sine, cosine;
    } else {
      Eigen::Matrix3d cross;
      cross << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
      rotation = cosine * Eigen::Matrix3d::Identity() + sine * cross + (1 - cosine) * axis * axis.transpose();
    }
    return [rotation, centre](const Eigen::VectorXd& p) -> Eigen::VectorXd {
      return centre + rotation * (p - centre);
    };
  }

  void read_explicit(const Tokens& t) {
    const size_t d = static_cast<size_t>(dimension_);
    long long index = 0;
    if (!parse_integer(t[0], std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max(), index))
      fail("expected 'index " + coordinate_names("", dimension_) +
           "', 'fixed REGION', 'moved REGION translate|rotate ...' or 'roi REGION', got '" + t[0] + "'");
    if (t.size() != 1 + d)
      fail("expected 'index " + coordinate_names("", dimension_) + "', got " + std::to_string(t.size()) + " fields");
    if (index < 0 || index >= rest_.vertex_count())
      fail("vertex index " + t[0] + " out of range [0, " + std::to_string(rest_.vertex_count()) + ")");
    Eigen::VectorXd p(static_cast<Index>(d));
    for (size_t a = 0; a < d; ++a) p(static_cast<Index>(a)) = number(t[1 + a], "coordinate");
    add(static_cast<Index>(index), p);
  }

  void add(Index v, const Eigen::VectorXd& position) {
    if (!position.allFinite())
      fail("the target of vertex " + std::to_string(v) + " is not finite: the motion moves it out of range");
    long& first = line_of_[static_cast<size_t>(v)];
    if (first)
      fail("conflicting constraints: vertex " + std::to_string(v) + " is already constrained on line " + std::to_string(first));
    first = line_;
    vertices_.push_back(v);
    rows_.push_back(position);
  }

  const std::string& source_;
  const Mesh& rest_;
  int dimension_;
  long line_ = 0;
  long roi_line_ = 0;
  std::vector<long> line_of_;  // per vertex: the line that constrains it (0: none)
  std::vector<Index> vertices_;
  std::vector<Eigen::VectorXd> rows_;
  Eigen::MatrixXd points_;
  double tolerance_ = 0;
};

}  // namespace

bool is_region_keyword(const std::string& word) { return word == "fixed" || word == "moved" || word == "roi"; }

HandleSet parse_handles(std::istream& in, const std::string& source, const Mesh& rest, int dimension) {
  HandleReader reader(source, rest, dimension);
  TextTokenizer lines(in, source);
  Tokens tokens;
  while (lines.next_line(tokens)) reader.read_line(tokens, lines.line());
  return reader.finish();
}

HandleSet read_handles(const std::string& path, const Mesh& rest, int dimension) {
  std::ifstream in = open_input_file(path, "handle");
  return parse_handles(in, path, rest, dimension);
}

HandleSet read_handles(const std::string& path, const Mesh& rest) { return read_handles(path, rest, rest.dimension()); }

}  // namespace sqe
