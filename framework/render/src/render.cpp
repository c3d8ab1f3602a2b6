#include "sqe/render/render.h"

#include <algorithm>
#include <cairo-svg.h>
#include <cairo.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "figure_layout.h"
#include "sqe/boundary_surface.h"
#include "sqe/io/atomic_file.h"
#include "sqe/io/file_names.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

using render_detail::FigureLayout;

constexpr double kMargin = 16;
constexpr double kRasterOversampling = 2;  // an SVG's embedded image: pixels per figure pixel
constexpr double kMaxRasterSide = 4096;
const std::array<double, 3> kHandleColour = {0.95, 0.3, 0.1};

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

ColourScale shared_scale(const std::vector<RenderPanel>& panels, const RenderOptions& options) {
  std::vector<double> all;
  for (const auto& p : panels) all.insert(all.end(), p.values.data(), p.values.data() + p.values.size());
  return colour_scale(all, options.low, options.high, options.clip_percentile, options.min_relative_range);
}

std::vector<std::string> titles_of(const std::vector<RenderPanel>& panels) {
  std::vector<std::string> titles;
  for (const auto& p : panels) titles.push_back(p.title);
  return titles;
}

/// Edges of `triangles` that only one of them has, as vertex pairs.
std::vector<std::array<Index, 2>> single_edges(const Mesh& mesh, const std::vector<Index>& triangles) {
  std::map<std::array<Index, 2>, int> count;
  for (Index t : triangles)
    for (int j = 0; j < 3; ++j) {
      const Index a = mesh.elements(t, j), b = mesh.elements(t, (j + 1) % 3);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::array<Index, 2>> edges;
  for (const auto& [edge, n] : count)
    if (n == 1) edges.push_back(edge);
  return edges;
}

/// Screen coordinates of a panel's vertices: planar meshes as they are (z = 0), surfaces through
/// the camera rotation.   vertices: |V| x 2 or 3 -> |V| x 3
Eigen::MatrixXd to_screen(const Eigen::MatrixXd& vertices, bool surface, const Eigen::Matrix3d& camera) {
  if (surface) return vertices * camera.transpose();
  Eigen::MatrixXd screen = Eigen::MatrixXd::Zero(vertices.rows(), 3);
  screen.leftCols(2) = vertices.leftCols(2);
  return screen;
}

/// The drawn extent of a panel in screen x and y: its mesh and its rest outline.
Eigen::AlignedBox2d screen_extent(const RenderPanel& panel, const Eigen::Matrix3d& camera) {
  const bool surface = is_drawn_as_surface(panel.mesh);
  Eigen::AlignedBox2d box;
  const Eigen::MatrixXd screen = to_screen(panel.mesh.vertices, surface, camera);
  for (Index v = 0; v < screen.rows(); ++v) box.extend(Eigen::Vector2d(screen(v, 0), screen(v, 1)));
  if (!surface && panel.rest_outline.rows() == panel.mesh.vertex_count() && panel.rest_outline.cols() >= 2) {
    for (Index v = 0; v < panel.rest_outline.rows(); ++v)
      box.extend(Eigen::Vector2d(panel.rest_outline(v, 0), panel.rest_outline(v, 1)));
  }
  return box;
}

/// Screen -> page points: an extent centred and fitted into the mesh box of a panel.
struct PanelFrame {
  double scale = 1, cx = 0, cy = 0;
  Eigen::Vector2d mid = Eigen::Vector2d::Zero();
  double x(double sx) const { return cx + scale * (sx - mid.x()); }
  double y(double sy) const { return cy - scale * (sy - mid.y()); }
};

PanelFrame panel_frame(const Eigen::AlignedBox2d& box, int index, const RenderOptions& options, double title_height) {
  const Eigen::Vector2d lo = box.min(), hi = box.max();
  const double box_w = options.panel_width - 2.0 * kMargin, box_h = options.panel_height - title_height - 2.0 * kMargin;
  const double extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-300});
  PanelFrame f;
  f.scale = std::min(box_w / std::max(hi.x() - lo.x(), extent * 1e-6), box_h / std::max(hi.y() - lo.y(), extent * 1e-6));
  f.cx = index * options.panel_width + kMargin + box_w / 2;
  f.cy = title_height + kMargin + box_h / 2;
  f.mid = (lo + hi) / 2;
  return f;
}

/// The triangles of handle regions (every vertex a handle), their outline, and the handles in no
/// such triangle (drawn as dots).
struct HandleDrawing {
  std::vector<char> region;  // per triangle
  std::vector<std::array<Index, 2>> outline;
  std::vector<Index> dots;
};

HandleDrawing handle_drawing(const Mesh& mesh, const std::vector<Index>& handles) {
  HandleDrawing d;
  std::vector<char> is_handle(static_cast<size_t>(mesh.vertex_count()), 0), covered = is_handle;
  for (Index v : handles)
    if (v >= 0 && v < mesh.vertex_count()) is_handle[static_cast<size_t>(v)] = 1;
  d.region.assign(static_cast<size_t>(mesh.element_count()), 0);
  std::vector<Index> region;
  for (Index t = 0; t < mesh.element_count(); ++t) {
    bool all = true;
    for (int j = 0; j < 3; ++j) all = all && is_handle[static_cast<size_t>(mesh.elements(t, j))];
    if (!all) continue;
    d.region[static_cast<size_t>(t)] = 1;
    region.push_back(t);
    for (int j = 0; j < 3; ++j) covered[static_cast<size_t>(mesh.elements(t, j))] = 1;
  }
  d.outline = single_edges(mesh, region);
  for (Index v : handles)
    if (v >= 0 && v < mesh.vertex_count() && !covered[static_cast<size_t>(v)]) d.dots.push_back(v);
  return d;
}

/// Draws one panel's mesh (rest outline, faces, handle regions and dots, flips) in page points.
void draw_mesh(cairo_t* cr, const RenderPanel& panel, const PanelFrame& frame, const RenderOptions& options,
               const ColourScale& scale, const Eigen::Matrix3d& camera) {
  const Mesh& mesh = panel.mesh;
  const bool surface = is_drawn_as_surface(mesh);
  const Eigen::MatrixXd screen = to_screen(mesh.vertices, surface, camera);
  auto px = [&](Index v) { return frame.x(screen(v, 0)); };
  auto py = [&](Index v) { return frame.y(screen(v, 1)); };
  auto path = [&](Index t) {
    cairo_move_to(cr, px(mesh.elements(t, 0)), py(mesh.elements(t, 0)));
    cairo_line_to(cr, px(mesh.elements(t, 1)), py(mesh.elements(t, 1)));
    cairo_line_to(cr, px(mesh.elements(t, 2)), py(mesh.elements(t, 2)));
    cairo_close_path(cr);
  };
  const Index triangles = mesh.element_count();
  std::vector<Index> all(static_cast<size_t>(triangles));
  for (Index t = 0; t < triangles; ++t) all[static_cast<size_t>(t)] = t;
  // The rest shape's boundary, dashed, under the mesh (planar panels).
  if (!surface && panel.rest_outline.rows() == mesh.vertex_count() && panel.rest_outline.cols() >= 2) {
    const double dash[2] = {5.0, 3.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    cairo_set_line_width(cr, 1.2);
    for (const auto& [a, b] : single_edges(mesh, all)) {
      cairo_move_to(cr, frame.x(panel.rest_outline(a, 0)), frame.y(panel.rest_outline(a, 1)));
      cairo_line_to(cr, frame.x(panel.rest_outline(b, 0)), frame.y(panel.rest_outline(b, 1)));
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  // Painter's order: far to near (screen z points at the viewer, so depth is -z).
  Eigen::VectorXd depth = panel.depth;
  if (depth.size() != triangles && surface) {
    depth.resize(triangles);
    for (Index t = 0; t < triangles; ++t)
      depth(t) = -(screen(mesh.elements(t, 0), 2) + screen(mesh.elements(t, 1), 2) + screen(mesh.elements(t, 2), 2));
  }
  std::vector<Index> order = all;
  if (depth.size() == triangles)
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return depth(a) > depth(b); });
  std::vector<char> is_flipped(static_cast<size_t>(triangles), 0);
  for (Index t : panel.flipped)
    if (t >= 0 && t < triangles) is_flipped[static_cast<size_t>(t)] = 1;
  const HandleDrawing handles = handle_drawing(mesh, panel.handles);
  // Both faces of an outline edge stroke it when painted, so that the later one does not cover it
  // and nearer faces hide it.
  std::set<std::array<Index, 2>> outline(handles.outline.begin(), handles.outline.end());
  // Light from the viewer's upper left, in screen coordinates.
  const Eigen::Vector3d light = Eigen::Vector3d(-0.4, 0.5, 1.0).normalized();
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (Index t : order) {
    std::array<double, 3> colour = {0.85, 0.85, 0.85};
    if (panel.values.size() != 0) colour = viridis((panel.values(t) - scale.low) / (scale.high - scale.low));
    const bool in_region = handles.region[static_cast<size_t>(t)];
    if (in_region)  // a tint that keeps the field readable underneath
      for (int c = 0; c < 3; ++c) colour[c] = 0.45 * colour[c] + 0.55 * kHandleColour[c];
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
    if (!outline.empty()) {
      bool any = false;
      for (int j = 0; j < 3; ++j) {
        const Index a = mesh.elements(t, j), b = mesh.elements(t, (j + 1) % 3);
        if (!outline.count({std::min(a, b), std::max(a, b)})) continue;
        cairo_move_to(cr, px(a), py(a));
        cairo_line_to(cr, px(b), py(b));
        any = true;
      }
      if (any) {
        cairo_set_source_rgb(cr, 0.55, 0.12, 0.02);
        cairo_set_line_width(cr, 1.4);
        cairo_stroke(cr);
      }
    }
    // Outlined in painting order, so that nearer faces hide the outlines behind them.
    if (is_flipped[static_cast<size_t>(t)]) {
      path(t);
      cairo_set_source_rgb(cr, 0.9, 0.05, 0.05);
      cairo_set_line_width(cr, 1.6);
      cairo_stroke(cr);
    }
  }
  // Handles in no region: dots, on a surface only those whose (area-weighted) normal faces the
  // viewer, and smaller when there are many.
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
  const double dot =
      std::clamp(4.0 * std::sqrt(50.0 / std::max<double>(1.0, static_cast<double>(handles.dots.size()))), 1.5, 4.0);
  for (Index v : handles.dots) {
    if (!facing[static_cast<size_t>(v)]) continue;
    cairo_arc(cr, px(v), py(v), dot, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, kHandleColour[0], kHandleColour[1], kHandleColour[2]);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, dot < 3 ? 0.5 : 1.0);
    cairo_stroke(cr);
  }
}

/// The mesh of a panel drawn into an image and painted into `cr` (an SVG of a large mesh stays small).
void draw_mesh_as_image(cairo_t* cr, const RenderPanel& panel, int index, const PanelFrame& frame,
                        const RenderOptions& options, const ColourScale& scale, const Eigen::Matrix3d& camera) {
  // Twice the figure's resolution, at most kMaxRasterSide pixels along a panel's longer side.
  const double pixels = std::min(kRasterOversampling * options.dpi / 96.0,
                                 kMaxRasterSide / std::max(options.panel_width, options.panel_height));
  const int w = static_cast<int>(std::ceil(options.panel_width * pixels));
  const int h = static_cast<int>(std::ceil(options.panel_height * pixels));
  cairo_surface_t* image = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cairo_t* icr = cairo_create(image);
  cairo_scale(icr, pixels, pixels);
  cairo_translate(icr, -static_cast<double>(index) * options.panel_width, 0);
  draw_mesh(icr, panel, frame, options, scale, camera);
  cairo_destroy(icr);
  cairo_surface_flush(image);
  cairo_save(cr);
  cairo_translate(cr, static_cast<double>(index) * options.panel_width, 0);
  cairo_scale(cr, 1 / pixels, 1 / pixels);
  cairo_set_source_surface(cr, image, 0, 0);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(image);
}

void draw_colorbar(cairo_t* cr, const FigureLayout& layout, const ColourScale& scale) {
  const double x0 = layout.bar_left, top = layout.bar_top, bottom = layout.bar_bottom, w = layout.bar_width;
  const int steps = 128;
  for (int i = 0; i < steps; ++i) {
    const auto c = viridis((i + 0.5) / steps);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    const double y = bottom - (bottom - top) * (i + 1) / steps;
    cairo_rectangle(cr, x0, y, w, (bottom - top) / steps + 0.5);
    cairo_fill(cr);
  }
  // Clipped ends: a triangle of the end's colour beyond the bar (values outside the scale).
  auto arrow = [&](double base, double tip, double t) {
    cairo_move_to(cr, x0, base);
    cairo_line_to(cr, x0 + w / 2, tip);
    cairo_line_to(cr, x0 + w, base);
    cairo_close_path(cr);
    const auto c = viridis(t);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  };
  if (scale.clipped_high) arrow(top, top - layout.arrow, 1.0);
  if (scale.clipped_low) arrow(bottom, bottom + layout.arrow, 0.0);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x0, top, w, bottom - top);
  cairo_stroke(cr);
}

void draw_all(cairo_t* cr, const std::vector<RenderPanel>& panels, const RenderOptions& options, bool vector) {
  const ColourScale scale = shared_scale(panels, options);
  const FigureLayout layout = render_detail::figure_layout(titles_of(panels), options, scale);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_scale(cr, layout.pixels_per_point, layout.pixels_per_point);
  // One camera for all panels (the first panel's principal frame when asked), so they compare.
  Eigen::Matrix3d camera = view_rotation(options);
  if (options.principal_axes && is_drawn_as_surface(panels.front().mesh))
    camera = camera * principal_frame(panels.front().mesh.vertices);
  Eigen::AlignedBox2d all;
  for (const auto& p : panels) all.extend(screen_extent(p, camera));
  for (size_t i = 0; i < panels.size(); ++i) {
    const int index = static_cast<int>(i);
    const Eigen::AlignedBox2d own_extent = screen_extent(panels[i], camera);
    PanelFrame frame = panel_frame(options.same_scale ? all : own_extent, index, options, layout.title_height);
    if (options.same_scale) frame.mid = own_extent.center();  // the shared zoom, each panel centred
    if (vector && panels[i].mesh.element_count() > options.svg_raster_triangles)
      draw_mesh_as_image(cr, panels[i], index, frame, options, scale, camera);
    else
      draw_mesh(cr, panels[i], frame, options, scale, camera);
  }
  draw_colorbar(cr, layout, scale);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  for (const auto& text : layout.texts) render_detail::show_text(cr, text);
}

}  // namespace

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

namespace {

/// Width of `panels` panels and the colour bar, in pixels (as a long long: it may overflow int).
long long figure_width(long long panels, const RenderOptions& options) {
  const double points = static_cast<double>(panels) * options.panel_width + render_detail::colorbar_column_width(options);
  return static_cast<long long>(std::ceil(points * options.dpi / 96.0));
}

/// Throws InvalidArgument (naming `path`) for sizes, a resolution or a font that make no figure.
void check_options(const std::string& path, const RenderOptions& o) {
  auto refuse = [&](const std::string& what) { throw InvalidArgument(path + ": " + what); };
  if (!(o.dpi >= 10 && o.dpi <= 2400)) refuse("the resolution must be 10 to 2400 dpi, got " + std::to_string(o.dpi));
  if (!(o.font_size >= 4 && o.font_size <= 200)) refuse("the font size must be 4 to 200 points, got " + std::to_string(o.font_size));
  const double least_height = render_detail::title_band_height(o) + 2 * kMargin + 16;
  if (o.panel_width < 2 * kMargin + 16 || o.panel_width > 20000 || o.panel_height < least_height || o.panel_height > 20000)
    refuse("a panel of " + std::to_string(o.panel_width) + " x " + std::to_string(o.panel_height) + " points is too " +
           (o.panel_width > 20000 || o.panel_height > 20000 ? "large (at most 20000)" : "small") + " for font size " +
           std::to_string(o.font_size) + " (at least " + std::to_string(static_cast<int>(2 * kMargin + 16)) + " x " +
           std::to_string(static_cast<int>(std::ceil(least_height))) + ")");
  if (!(o.clip_percentile > 0 && o.clip_percentile <= 100))
    refuse("the clipping percentile must be in (0, 100], got " + std::to_string(o.clip_percentile));
  if (static_cast<double>(o.panel_height) * o.dpi / 96.0 > kMaxPngWidth)
    refuse("the figure would be more than " + std::to_string(kMaxPngWidth) + " pixels high");
}

}  // namespace

std::pair<int, int> render_size(int panels, const RenderOptions& options) {
  return {static_cast<int>(figure_width(panels, options)),
          static_cast<int>(std::ceil(options.panel_height * options.dpi / 96.0))};
}

std::vector<FigureText> figure_texts(const std::vector<RenderPanel>& panels, const RenderOptions& options) {
  const render_detail::FigureLayout layout =
      render_detail::figure_layout(titles_of(panels), options, shared_scale(panels, options));
  std::vector<FigureText> texts;
  for (const auto& t : layout.texts) {
    const auto box = render_detail::ink_box(t);
    const double k = layout.pixels_per_point;
    texts.push_back({t.text, k * box[0], k * box[1], k * box[2], k * box[3], t.font_size, t.panel});
  }
  return texts;
}

void check_image_format(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext != "png" && ext != "svg")
    throw InvalidArgument(path + ": " + (ext.empty() ? std::string("no extension") : "unknown image format '." + ext + "'") +
                          " (known: .png .svg)");
}

void check_figure_size(const std::string& path, long long panels, const RenderOptions& options) {
  check_options(path, options);
  const long long width = figure_width(panels, options);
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
    if (p.rest_outline.size() != 0 && (p.rest_outline.rows() != p.mesh.vertex_count() || p.rest_outline.cols() < 2))
      throw InvalidArgument(path + ": panel '" + p.title + "' has a rest outline of " + std::to_string(p.rest_outline.rows()) +
                            " x " + std::to_string(p.rest_outline.cols()) + " for " + std::to_string(p.mesh.vertex_count()) +
                            " vertices");
  }
  check_figure_size(path, static_cast<long long>(panels.size()), options);
  const auto [width, height] = render_size(static_cast<int>(panels.size()), options);
  const std::string ext = lowercase_extension(path);
  std::string bytes;
  if (ext == "png") {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    cairo_t* cr = cairo_create(surface);
    draw_all(cr, panels, options, false);
    cairo_destroy(cr);
    const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append_to_string, &bytes);
    cairo_surface_destroy(surface);
    if (status != CAIRO_STATUS_SUCCESS) throw Error(path + ": PNG encoding failed: " + cairo_status_to_string(status));
  } else if (ext == "svg") {
    cairo_surface_t* surface = cairo_svg_surface_create_for_stream(append_to_string, &bytes, width, height);
    cairo_t* cr = cairo_create(surface);
    draw_all(cr, panels, options, true);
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
