// sqe::render's figures: panels of results, their checks and sizes, written atomically; the
// drawing itself is Cairo's (figure_drawing.h), from the module a shared build loads on the first
// figure.
#include "sqe/render/render.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "figure_drawing.h"
#include "sqe/boundary_surface.h"
#include "sqe/errors.h"
#include "sqe/io/atomic_file.h"
#include "sqe/io/file_names.h"

#ifdef SQE_RENDER_CAIRO_MODULE_FILE
#include <dlfcn.h>

#include <mutex>

#include "sqe/loadable_module.h"
#include "sqe/version.h"
#endif

namespace sqe {

namespace render_detail {

#ifdef SQE_RENDER_CAIRO_MODULE_FILE
namespace {
/// The address the module's folder is found from: this file's own.
const char kHere = 0;
}  // namespace

const FigureDrawing& figure_drawing() {
  static std::mutex mutex;
  static const FigureDrawing* drawing = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (drawing) return *drawing;
  std::string path, why;
  drawing = load_module_table<FigureDrawing>(
      &kHere, SQE_RENDER_CAIRO_MODULE_FILE, RTLD_NOW | RTLD_LOCAL, "sqe_render_cairo_module", kFigureDrawingLayout,
      SQE_VERSION_STRING, [](const FigureDrawing& d) { return d.encode && d.texts && d.colorbar_column_width; }, path, why);
  if (!drawing) throw Error("figures are not available: the drawing module " + why);
  return *drawing;
}
#else
const FigureDrawing& figure_drawing() { return cairo_figure_drawing(); }
#endif

}  // namespace render_detail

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
  const double points = static_cast<double>(panels) * options.panel_width + render_detail::figure_drawing().colorbar_column_width(options);
  return static_cast<long long>(std::ceil(points * options.dpi / 96.0));
}

/// Throws InvalidArgument (naming `path`) for sizes, a resolution or a font that make no figure.
void check_options(const std::string& path, const RenderOptions& o) {
  auto refuse = [&](const std::string& what) { throw InvalidArgument(path + ": " + what); };
  if (!(o.dpi >= 10 && o.dpi <= 2400)) refuse("the resolution must be 10 to 2400 dpi, got " + std::to_string(o.dpi));
  if (!(o.font_size >= 4 && o.font_size <= 200)) refuse("the font size must be 4 to 200 points, got " + std::to_string(o.font_size));
  const double least_height = render_detail::title_band_height(o) + 2 * render_detail::kMargin + 16;
  if (o.panel_width < 2 * render_detail::kMargin + 16 || o.panel_width > 20000 || o.panel_height < least_height || o.panel_height > 20000)
    refuse("a panel of " + std::to_string(o.panel_width) + " x " + std::to_string(o.panel_height) + " points is too " +
           (o.panel_width > 20000 || o.panel_height > 20000 ? "large (at most 20000)" : "small") + " for font size " +
           std::to_string(o.font_size) + " (at least " + std::to_string(static_cast<int>(2 * render_detail::kMargin + 16)) + " x " +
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
  return render_detail::figure_drawing().texts(panels, options);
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
  if (ext != "png" && ext != "svg") throw InvalidArgument(path + ": unknown image format '." + ext + "' (known: .png .svg)");
  const std::string bytes = render_detail::figure_drawing().encode(path, panels, options, ext == "svg", width, height);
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
