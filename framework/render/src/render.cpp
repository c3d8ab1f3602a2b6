#include "sqe/render/render.h"

#include <algorithm>
#include <cairo-svg.h>
#include <cairo.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <vector>

#include "sqe/boundary_surface.h"
#include "sqe/io/atomic_file.h"
#include "sqe/io/file_names.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

constexpr int kTitleHeight = 34;
constexpr int kMargin = 16;
constexpr int kColorbarWidth = 90;

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::pair<double, double> colour_scale(const std::vector<RenderPanel>& panels, const RenderOptions& options) {
  std::vector<double> all;
  for (const auto& p : panels) all.insert(all.end(), p.values.data(), p.values.data() + p.values.size());
  return colour_range(all, options.low, options.high);
}

void draw_panel(cairo_t* cr, const RenderPanel& panel, double x0, double y0, const RenderOptions& options,
                std::pair<double, double> scale, const Eigen::Matrix3d& camera) {
  const Mesh& mesh = panel.mesh;
  // Title.
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 15);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, panel.title.c_str(), &extents);
  cairo_move_to(cr, x0 + (options.panel_width - extents.width) / 2, y0 + 22);
  cairo_show_text(cr, panel.title.c_str());
  // Screen coordinates: planar meshes as they are, surfaces through the camera rotation.
  const bool surface = is_drawn_as_surface(mesh);
  Eigen::MatrixXd screen(mesh.vertex_count(), 3);
  if (surface) {
    screen = mesh.vertices * camera.transpose();
  } else {
    screen.leftCols(2) = mesh.vertices.leftCols(2);
    screen.col(2).setZero();
  }
  // Fit the mesh into the panel, y up.
  const Eigen::Vector2d lo = screen.leftCols(2).colwise().minCoeff().transpose();
  const Eigen::Vector2d hi = screen.leftCols(2).colwise().maxCoeff().transpose();
  const double box_w = options.panel_width - 2.0 * kMargin, box_h = options.panel_height - kTitleHeight - 2.0 * kMargin;
  const double extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-300});
  const double s = std::min(box_w / std::max(hi.x() - lo.x(), extent * 1e-6), box_h / std::max(hi.y() - lo.y(), extent * 1e-6));
  const double cx = x0 + kMargin + box_w / 2, cy = y0 + kTitleHeight + kMargin + box_h / 2;
  const Eigen::Vector2d mid = (lo + hi) / 2;
  auto px = [&](Index v) { return cx + s * (screen(v, 0) - mid.x()); };
  auto py = [&](Index v) { return cy - s * (screen(v, 1) - mid.y()); };
  auto path = [&](Index t) {
    cairo_move_to(cr, px(mesh.elements(t, 0)), py(mesh.elements(t, 0)));
    cairo_line_to(cr, px(mesh.elements(t, 1)), py(mesh.elements(t, 1)));
    cairo_line_to(cr, px(mesh.elements(t, 2)), py(mesh.elements(t, 2)));
    cairo_close_path(cr);
  };
  // Painter's order: far to near (screen z points at the viewer, so depth is -z).
  const Index triangles = mesh.element_count();
  Eigen::VectorXd depth = panel.depth;
  if (depth.size() != triangles && surface) {
    depth.resize(triangles);
    for (Index t = 0; t < triangles; ++t)
      depth(t) = -(screen(mesh.elements(t, 0), 2) + screen(mesh.elements(t, 1), 2) + screen(mesh.elements(t, 2), 2));
  }
  std::vector<Index> order(static_cast<size_t>(triangles));
  for (Index t = 0; t < triangles; ++t) order[static_cast<size_t>(t)] = t;
  if (depth.size() == triangles)
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return depth(a) > depth(b); });
  std::vector<char> is_flipped(static_cast<size_t>(triangles), 0);
  for (Index t : panel.flipped)
    if (t >= 0 && t < triangles) is_flipped[static_cast<size_t>(t)] = 1;
  // Light from the viewer's upper left, in screen coordinates.
  const Eigen::Vector3d light = Eigen::Vector3d(-0.4, 0.5, 1.0).normalized();
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (Index t : order) {
    std::array<double, 3> colour = {0.85, 0.85, 0.85};
    if (panel.values.size() != 0) colour = viridis((panel.values(t) - scale.first) / (scale.second - scale.first));
    if (surface) {
      const Eigen::Vector3d a = screen.row(mesh.elements(t, 0)), b = screen.row(mesh.elements(t, 1)),
                            c = screen.row(mesh.elements(t, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double length = n.norm();
      const double lambert = length > 0 ? std::abs(n.dot(light)) / length : 1.0;
      const double shade = options.ambient + (1.0 - options.ambient) * lambert;
      for (double& channel : colour) channel *= shade;
    }
    path(t);
    cairo_set_source_rgb(cr, colour[0], colour[1], colour[2]);
    cairo_fill_preserve(cr);
    if (options.draw_edges) {
      cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.18);
      cairo_set_line_width(cr, 0.4);
      cairo_stroke(cr);
    } else {
      // A hairline of the face's own colour closes the anti-aliasing seams between neighbours.
      cairo_set_line_width(cr, 0.6);
      cairo_stroke(cr);
    }
    // Outlined in painting order, so that nearer faces hide the outlines behind them.
    if (is_flipped[static_cast<size_t>(t)]) {
      path(t);
      cairo_set_source_rgb(cr, 0.9, 0.05, 0.05);
      cairo_set_line_width(cr, 1.6);
      cairo_stroke(cr);
    }
  }
  // Handles: on a surface only those whose (area-weighted) normal faces the viewer, and smaller
  // when there are many, so that a region of handles does not hide the result.
  std::vector<char> facing(static_cast<size_t>(mesh.vertex_count()), 1);
  if (surface) {
    Eigen::VectorXd normal_z = Eigen::VectorXd::Zero(mesh.vertex_count());
    for (Index t = 0; t < triangles; ++t) {
      const Eigen::Vector3d a = screen.row(mesh.elements(t, 0)), b = screen.row(mesh.elements(t, 1)),
                            c = screen.row(mesh.elements(t, 2));
      const double z = (b - a).cross(c - a).z();
      for (int j = 0; j < 3; ++j) normal_z(mesh.elements(t, j)) += z;
    }
    for (Index v = 0; v < mesh.vertex_count(); ++v) facing[static_cast<size_t>(v)] = normal_z(v) > 0;
  }
  const double dot = std::clamp(4.0 * std::sqrt(50.0 / std::max<double>(1.0, static_cast<double>(panel.handles.size()))), 1.5, 4.0);
  for (Index v : panel.handles) {
    if (v < 0 || v >= mesh.vertex_count() || !facing[static_cast<size_t>(v)]) continue;
    cairo_arc(cr, px(v), py(v), dot, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, 0.95, 0.3, 0.1);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, dot < 3 ? 0.5 : 1.0);
    cairo_stroke(cr);
  }
}

void draw_colorbar(cairo_t* cr, double x0, double height, const RenderOptions& options, std::pair<double, double> scale) {
  const double top = kTitleHeight + kMargin, bottom = height - kMargin, w = 18;
  const int steps = 128;
  for (int i = 0; i < steps; ++i) {
    const auto c = viridis((i + 0.5) / steps);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    const double y = bottom - (bottom - top) * (i + 1) / steps;
    cairo_rectangle(cr, x0, y, w, (bottom - top) / steps + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x0, top, w, bottom - top);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  auto label = [&](double value, double y) {
    std::ostringstream s;
    s.precision(3);
    s << value;
    cairo_move_to(cr, x0 + w + 4, y + 4);
    cairo_show_text(cr, s.str().c_str());
  };
  label(scale.second, top);
  label((scale.first + scale.second) / 2, (top + bottom) / 2);
  label(scale.first, bottom);
  cairo_move_to(cr, x0 - 6, top - 10);
  cairo_show_text(cr, options.colorbar_label.c_str());
}

void draw_all(cairo_t* cr, const std::vector<RenderPanel>& panels, const RenderOptions& options, int width, int height) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const auto scale = colour_scale(panels, options);
  // One camera for all panels (the first panel's principal frame when asked), so they compare.
  Eigen::Matrix3d camera = view_rotation(options);
  if (options.principal_axes && is_drawn_as_surface(panels.front().mesh))
    camera = camera * principal_frame(panels.front().mesh.vertices);
  for (size_t i = 0; i < panels.size(); ++i)
    draw_panel(cr, panels[i], static_cast<double>(i) * options.panel_width, 0.0, options, scale, camera);
  draw_colorbar(cr, width - kColorbarWidth + 12.0, height, options, scale);
}

}  // namespace

std::array<double, 3> viridis(double t) {
  // Viridis at 9 evenly spaced stops (matplotlib's table), linearly interpolated.
  static const double stops[9][3] = {{0.267004, 0.004874, 0.329415}, {0.278826, 0.175490, 0.483397},
                                     {0.229739, 0.322361, 0.545706}, {0.172719, 0.448791, 0.557885},
                                     {0.127568, 0.566949, 0.550556}, {0.157851, 0.683765, 0.501686},
                                     {0.369214, 0.788888, 0.382914}, {0.678489, 0.863742, 0.189503},
                                     {0.993248, 0.906157, 0.143936}};
  if (!std::isfinite(t)) t = t > 0 ? 1.0 : 0.0;
  t = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(t));
  const double f = t - i;
  return {stops[i][0] + f * (stops[i + 1][0] - stops[i][0]), stops[i][1] + f * (stops[i + 1][1] - stops[i][1]),
          stops[i][2] + f * (stops[i + 1][2] - stops[i][2])};
}

std::pair<double, double> colour_range(std::vector<double> values, double low, double high) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (std::isnan(low)) low = 0.0;
  if (std::isnan(high)) {
    if (values.empty()) {
      high = 1.0;
    } else {
      const size_t k = static_cast<size_t>(0.99 * static_cast<double>(values.size() - 1));
      std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
      high = values[k];
    }
  }
  if (!(high > low)) high = low + 1.0;
  return {low, high};
}

Eigen::Matrix3d view_rotation(const RenderOptions& options) {
  const double azimuth = options.azimuth_degrees * M_PI / 180.0, elevation = options.elevation_degrees * M_PI / 180.0;
  // World -> camera: turn by -azimuth about y, then tilt by elevation about the camera's x.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(-azimuth, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(elevation, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return tilt * turn;
}

Eigen::Matrix3d principal_frame(const Eigen::MatrixXd& vertices) {
  if (vertices.cols() != 3 || vertices.rows() < 3) return Eigen::Matrix3d::Identity();
  const Eigen::RowVector3d mean = vertices.colwise().mean();
  const Eigen::MatrixXd centred = vertices.rowwise() - mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(centred.transpose() * centred);
  // Eigenvalues ascending: the largest spread along screen x, the next along y, the least towards
  // the viewer. Signs: x's largest component positive, y's world-y component positive when it has
  // one (a mesh modelled y-up stays upright), z completes a right-handed frame.
  Eigen::Vector3d x = eigen.eigenvectors().col(2), y = eigen.eigenvectors().col(1);
  Eigen::Index largest = 0;
  x.cwiseAbs().maxCoeff(&largest);
  if (x(largest) < 0) x = -x;
  y.cwiseAbs().maxCoeff(&largest);
  if (y(1) < 0 || (y(1) == 0 && y(largest) < 0)) y = -y;
  Eigen::Matrix3d frame;
  frame.row(0) = x.transpose();
  frame.row(1) = y.transpose();
  frame.row(2) = x.cross(y).transpose();
  return frame;
}

bool is_drawn_as_surface(const Mesh& mesh) {
  return mesh.dimension() == 3 && mesh.vertex_count() > 0 && mesh.vertices.col(2).cwiseAbs().maxCoeff() > 0.0;
}

RenderPanel element_panel(const std::string& title, const Mesh& mesh, const Eigen::VectorXd& values,
                          const std::vector<Index>& flipped, const std::vector<Index>& handles) {
  RenderPanel panel;
  panel.title = title;
  if (!mesh.is_tetrahedral()) {
    panel.mesh = mesh;
    panel.values = values;
    panel.flipped = flipped;
    panel.handles = handles;
    return panel;
  }
  const BoundarySurface boundary = boundary_surface(mesh);
  panel.mesh = boundary.surface;
  if (values.size() != 0) panel.values = per_boundary_face(boundary, values);
  std::vector<char> is_flipped(static_cast<size_t>(mesh.element_count()), 0);
  for (Index tet : flipped) is_flipped[static_cast<size_t>(tet)] = 1;
  for (Index f = 0; f < boundary.face_count(); ++f)
    if (is_flipped[static_cast<size_t>(boundary.tet(f))]) panel.flipped.push_back(f);
  std::vector<Index> surface_index(static_cast<size_t>(mesh.vertex_count()), -1);
  for (Index i = 0; i < boundary.vertex.size(); ++i) surface_index[static_cast<size_t>(boundary.vertex(i))] = i;
  for (Index v : handles)
    if (surface_index[static_cast<size_t>(v)] >= 0) panel.handles.push_back(surface_index[static_cast<size_t>(v)]);
  return panel;
}

std::pair<int, int> render_size(int panels, const RenderOptions& options) {
  return {panels * options.panel_width + kColorbarWidth, options.panel_height};
}

void check_image_format(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext != "png" && ext != "svg")
    throw InvalidArgument(path + ": " + (ext.empty() ? std::string("no extension") : "unknown image format '." + ext + "'") +
                          " (known: .png .svg)");
}

void check_figure_size(const std::string& path, long long panels, const RenderOptions& options) {
  const long long width = panels * options.panel_width + kColorbarWidth;
  const long long limit = lowercase_extension(path) == "png" ? kMaxPngWidth : std::numeric_limits<int>::max();
  if (width > limit)
    throw InvalidArgument(path + ": " + std::to_string(panels) + " panels make a figure " + std::to_string(width) +
                          " pixels wide, more than the " + std::to_string(limit) +
                          " an image may be (fewer panels, or .svg)");
}

namespace {

void render(OutputFiles* files, const std::string& path, const std::vector<RenderPanel>& panels,
            const RenderOptions& options) {
  check_image_format(path);
  if (panels.empty()) throw InvalidArgument(path + ": nothing to render");
  for (const auto& p : panels) {
    if (p.mesh.simplex_size() != 3 || p.mesh.vertex_count() == 0)
      throw InvalidArgument(path + ": panel '" + p.title + "' is not a triangle mesh");
    if (p.values.size() != 0 && p.values.size() != p.mesh.element_count())
      throw InvalidArgument(path + ": panel '" + p.title + "' has " + std::to_string(p.values.size()) +
                            " values for " + std::to_string(p.mesh.element_count()) + " triangles");
  }
  check_figure_size(path, static_cast<long long>(panels.size()), options);
  const auto [width, height] = render_size(static_cast<int>(panels.size()), options);
  const std::string ext = lowercase_extension(path);
  std::string bytes;
  if (ext == "png") {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    cairo_t* cr = cairo_create(surface);
    draw_all(cr, panels, options, width, height);
    cairo_destroy(cr);
    const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append_to_string, &bytes);
    cairo_surface_destroy(surface);
    if (status != CAIRO_STATUS_SUCCESS) throw Error(path + ": PNG encoding failed: " + cairo_status_to_string(status));
  } else if (ext == "svg") {
    cairo_surface_t* surface = cairo_svg_surface_create_for_stream(append_to_string, &bytes, width, height);
    cairo_t* cr = cairo_create(surface);
    draw_all(cr, panels, options, width, height);
    cairo_destroy(cr);
    cairo_surface_finish(surface);
    const cairo_status_t status = cairo_surface_status(surface);
    cairo_surface_destroy(surface);
    if (status != CAIRO_STATUS_SUCCESS) throw Error(path + ": SVG output failed: " + cairo_status_to_string(status));
  } else {
    throw InvalidArgument(path + ": unknown image format '." + ext + "' (known: .png .svg)");
  }
  const auto write = [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); };
  if (files) files->write(path, write);
  else write_file_atomically(path, write);
}

}  // namespace

void render_panels(const std::string& path, const std::vector<RenderPanel>& panels, const RenderOptions& options) {
  render(nullptr, path, panels, options);
}

void render_panels(OutputFiles& files, const std::string& path, const std::vector<RenderPanel>& panels,
                   const RenderOptions& options) {
  render(&files, path, panels, options);
}

}  // namespace sqe
