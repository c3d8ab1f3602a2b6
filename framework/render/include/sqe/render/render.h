#pragma once
// Figures of results: PNG or SVG (Cairo), one panel per result side by side, triangles coloured
// by a per-triangle value with a perceptual colour map (viridis) on a scale shared by all panels,
// handle regions tinted and outlined (single handle vertices as dots), flipped triangles outlined
// in red, a colour bar that marks clipped values. Planar meshes are drawn flat (optionally over
// the rest shape's outline); surfaces (and the boundary of a tet mesh) are projected
// orthographically from a view direction, painted far to near and Lambert-shaded by a light at the
// viewer's upper left. Every panel has the same camera and, by default, the same zoom.
#include <array>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "sqe/io/atomic_file.h"
#include "sqe/mesh.h"

namespace sqe {

struct RenderPanel {
  std::string title;
  /// Triangle mesh in its drawn (deformed) pose: vertices |V| x 2 (planar) or |V| x 3 (a surface;
  /// drawn flat when every z is 0).
  Mesh mesh;
  /// One value per triangle for the colour (empty: light grey).
  Eigen::VectorXd values;
  std::vector<Index> handles;
  std::vector<Index> flipped;
  /// Optional depth per triangle (larger = farther): triangles are painted far to near. Empty:
  /// the depth of the projected centroid for surfaces, index order for planar meshes.
  Eigen::VectorXd depth;
  /// Optional rest pose of the same triangles (|V| x 2 or |V| x 3, planar panels only): its
  /// boundary is drawn as a dashed grey outline under the mesh.
  Eigen::MatrixXd rest_outline;
};

struct RenderOptions {
  /// Panel size in points (1/96 inch); the image has panel_width * dpi / 96 pixels per panel.
  int panel_width = 420;
  int panel_height = 420;
  /// Pixels per inch of a PNG (and the scale of an SVG's user units): 96 draws one pixel per point.
  double dpi = 96.0;
  /// Titles' font size in points; the colour bar's numbers and label are 3/4 of it. A title wider
  /// than its panel is set smaller (down to 1/2), then shortened with "...".
  double font_size = 15.0;
  std::string colorbar_label = "energy density";
  /// Colour scale [low, high] shared by all panels; NaN: 0 and the clip_percentile-th percentile of
  /// all values (isolated spikes at handles would wash out everything else). Values outside clamp,
  /// and the colour bar gets a triangle at each clipped end.
  double low = std::numeric_limits<double>::quiet_NaN();
  double high = std::numeric_limits<double>::quiet_NaN();
  /// Percentile in (0, 100] of the automatic high end (100: the largest value, nothing clipped).
  double clip_percentile = 99.0;
  /// Smallest high - low, relative to the field's scale max(1, |low|, |high|): a field that is 0 up
  /// to round-off (a rest pose against itself) is drawn as its low colour, not stretched.
  double min_relative_range = 1e-6;
  /// One zoom and centre for all panels (the union of their extents), so that sizes compare; false:
  /// each panel fills its own box (parametrisations of arbitrary scale).
  bool same_scale = true;
  /// SVG: panels of more triangles than this are painted as an embedded image (at twice the
  /// figure's resolution, at most 4096 pixels along a panel's longer side) under vector titles
  /// and colour bar, so that large meshes stay small.
  long long svg_raster_triangles = 20000;
  bool draw_edges = true;
  /// Surfaces: the camera turns by azimuth about the y axis, then by elevation about its x axis,
  /// and looks along -z (azimuth = elevation = 0: the xy-plane as a planar mesh is drawn).
  double azimuth_degrees = 30.0;
  double elevation_degrees = 20.0;
  /// Surfaces: first align the camera with the principal axes of the first panel's vertices
  /// (largest spread across the picture, least towards the viewer), then turn it as above.
  bool principal_axes = false;
  /// Surfaces: fraction of the colour kept on faces turned away from the light (two-sided Lambert:
  /// shade = ambient + (1 - ambient) |n . l|).
  double ambient = 0.35;
};

/// The camera rotation of `options`: rows are the screen x, screen y and towards-viewer axes in
/// world coordinates.
Eigen::Matrix3d view_rotation(const RenderOptions& options);

/// The principal axes of `vertices` (|V| x 3) as the rows of a rotation: largest spread first,
/// least spread last (right-handed); the identity for fewer than 3 points or 2D vertices.
Eigen::Matrix3d principal_frame(const Eigen::MatrixXd& vertices);

/// True when the panel's mesh is drawn as a surface (3 coordinates, some z non-zero).
bool is_drawn_as_surface(const Mesh& mesh);

/// The panel of a result on any mesh: a triangle mesh as it is, a tet mesh as its boundary surface
/// (render draws triangles), each face taking its tet's value, the faces of `flipped` tets outlined
/// and the `handles` that lie on the boundary marked. `mesh` is in its drawn (deformed) pose;
/// `values`, `flipped` and `handles` index its elements and vertices.   values: |T| (or empty)
RenderPanel element_panel(const std::string& title, const Mesh& mesh, const Eigen::VectorXd& values,
                          const std::vector<Index>& flipped = {}, const std::vector<Index>& handles = {});

/// Width and height in pixels of the image render_panels writes for `panels` panels.
std::pair<int, int> render_size(int panels, const RenderOptions& options = {});

/// One line of text of a figure, where render_panels draws it: its ink box in pixels (x right,
/// y down from the image's top left) and its font size in points.
struct FigureText {
  std::string text;  // as drawn (a long title shortened with "...")
  double left = 0, top = 0, right = 0, bottom = 0;
  double font_size = 0;
  int panel = -1;  // the panel of a title, -1 for the colour bar's numbers and label
};

/// Every text render_panels draws for `panels`: the titles, the colour bar's numbers and its label.
/// Throws as render_panels for panels that do not match their values.
std::vector<FigureText> figure_texts(const std::vector<RenderPanel>& panels, const RenderOptions& options = {});

/// Writes the panels to `path` (.png or .svg), atomically. Throws InvalidArgument for an unknown
/// extension, no panels, or values that do not match the triangles; Error when writing fails.
void render_panels(const std::string& path, const std::vector<RenderPanel>& panels, const RenderOptions& options = {});
/// The same, as one output of `files`: written to its temporary, in place at files.commit().
void render_panels(OutputFiles& files, const std::string& path, const std::vector<RenderPanel>& panels,
                   const RenderOptions& options = {});
/// Throws InvalidArgument unless `path` ends in .png or .svg: for checking an output before the
/// work that produces it.
void check_image_format(const std::string& path);

/// The widest PNG figure Cairo can encode, in pixels.
constexpr int kMaxPngWidth = 32767;
/// Throws InvalidArgument (naming `path`, the panel count and the width) when `panels` panels make
/// a PNG wider than kMaxPngWidth or overflow any size: for checking a figure before the work that
/// fills it (an SVG has no such limit).
void check_figure_size(const std::string& path, long long panels, const RenderOptions& options = {});

/// A colour scale and whether values fall outside it (the colour bar's clipping marks).
struct ColourScale {
  double low = 0, high = 1;
  bool clipped_low = false, clipped_high = false;  // some finite value below low / above high
};

/// The colour scale of `values` (non-finite ones ignored): NaN low means 0, NaN high the
/// `percentile`-th percentile (in (0, 100]); high - low is at least min_relative_range times
/// max(1, |low|, |high|). Throws InvalidArgument for a percentile or range out of bounds.
ColourScale colour_scale(std::vector<double> values, double low, double high, double percentile = 99.0,
                         double min_relative_range = 1e-6);
/// colour_scale's [low, high].
std::pair<double, double> colour_range(std::vector<double> values, double low, double high);

/// Viridis colour of t in [0, 1] (clamped) as RGB in [0, 1].
std::array<double, 3> viridis(double t);

}  // namespace sqe
