#pragma once
// Figures of results: PNG or SVG (Cairo), one panel per result side by side, triangles coloured
// by a per-triangle value with a perceptual colour map (viridis) on a scale shared by all panels,
// handles as dots, flipped triangles outlined in red, a colour bar. Planar meshes are drawn flat;
// surfaces (and the boundary of a tet mesh) are projected orthographically from a view direction,
// painted far to near and Lambert-shaded by a light at the viewer's upper left.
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
};

struct RenderOptions {
  int panel_width = 420;
  int panel_height = 420;
  std::string colorbar_label = "energy density";
  /// Colour scale [low, high] shared by all panels; NaN: 0 and the 99th percentile of all
  /// values (isolated spikes at handles would wash out everything else). Values above clamp.
  double low = std::numeric_limits<double>::quiet_NaN();
  double high = std::numeric_limits<double>::quiet_NaN();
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

/// The colour scale [low, high] of `values` (non-finite ones ignored): NaN low means 0, NaN high
/// the 99th percentile; high > low always (low + 1 when the values are constant).
std::pair<double, double> colour_range(std::vector<double> values, double low, double high);

/// Viridis colour of t in [0, 1] (clamped) as RGB in [0, 1].
std::array<double, 3> viridis(double t);

}  // namespace sqe
