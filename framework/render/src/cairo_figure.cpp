// Figures drawn with Cairo: the panels' meshes (far to near, shaded, handles, flips, rest
// outlines), the colour bar and the texts figure_layout places, encoded as PNG or SVG. In a shared
// build this file and figure_layout.cpp are the module libsqe_render_cairo (figure_drawing.h).
#include <cairo-svg.h>
#include <cairo.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "figure_drawing.h"
#include "figure_layout.h"
#include "sqe/errors.h"
#include "sqe/render/render.h"
#ifdef SQE_RENDER_CAIRO_MODULE
#include "sqe/version.h"
#endif

namespace sqe::render_detail {
namespace {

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


std::string encode(const std::string& path, const std::vector<RenderPanel>& panels, const RenderOptions& options,
                   bool svg, int width, int height) {
  std::string bytes;
  if (!svg) {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    cairo_t* cr = cairo_create(surface);
    draw_all(cr, panels, options, false);
    cairo_destroy(cr);
    const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append_to_string, &bytes);
    cairo_surface_destroy(surface);
    if (status != CAIRO_STATUS_SUCCESS) throw Error(path + ": PNG encoding failed: " + cairo_status_to_string(status));
  } else {
    cairo_surface_t* surface = cairo_svg_surface_create_for_stream(append_to_string, &bytes, width, height);
    cairo_t* cr = cairo_create(surface);
    draw_all(cr, panels, options, true);
    cairo_destroy(cr);
    cairo_surface_finish(surface);
    const cairo_status_t status = cairo_surface_status(surface);
    cairo_surface_destroy(surface);
    if (status != CAIRO_STATUS_SUCCESS) throw Error(path + ": SVG output failed: " + cairo_status_to_string(status));
  }
  return bytes;
}

std::vector<FigureText> texts(const std::vector<RenderPanel>& panels, const RenderOptions& options) {
  const FigureLayout layout = figure_layout(titles_of(panels), options, shared_scale(panels, options));
  std::vector<FigureText> texts;
  for (const auto& t : layout.texts) {
    const auto box = ink_box(t);
    const double k = layout.pixels_per_point;
    texts.push_back({t.text, k * box[0], k * box[1], k * box[2], k * box[3], t.font_size, t.panel});
  }
  return texts;
}

}  // namespace

const FigureDrawing& cairo_figure_drawing() {
#ifdef SQE_RENDER_CAIRO_MODULE
  static const FigureDrawing drawing{kFigureDrawingLayout, SQE_VERSION_STRING, encode, texts, colorbar_column_width};
#else
  static const FigureDrawing drawing{kFigureDrawingLayout, nullptr, encode, texts, colorbar_column_width};
#endif
  return drawing;
}

}  // namespace sqe::render_detail

#ifdef SQE_RENDER_CAIRO_MODULE
extern "C" const sqe::render_detail::FigureDrawing* sqe_render_cairo_module() {
  return &sqe::render_detail::cairo_figure_drawing();
}
#endif
