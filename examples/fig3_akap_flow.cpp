// Fig. 3 of the paper: continuous AKAP deformation (sec. 5.4) for beta 0 against beta > 0.
//  - planar: a 4 x 1 bar, its left end held, its right end turned by 150 degrees about its own
//    centre and carried over the bar's middle while the bar flows;
//  - volume: a 4 x 1 x 1 tet bar, its left end held, its right end twisted by 120 degrees about
//    the long axis (and tet_bar.mesh of the shared data when given).
// Prints flips and isometric distortion vs rest for each beta, and writes one figure per shape
// (panels beta = 0, 0.2, 0.4, coloured by isometric distortion; tets: the boundary, shaded).
// Usage: example_fig3 [OUT_DIR] [SHARED_DATA_DIR]
#include <cstdio>
#include <filesystem>

#include "sqe/backends.h"
#include "sqe/errors.h"
#include "sqe/sqe.h"

namespace {

using namespace sqe;

/// The vertices with coordinate `axis` within 1e-9 of `value`.
std::vector<Index> vertices_at(const Mesh& mesh, int axis, double value) {
  std::vector<Index> found;
  for (Index v = 0; v < mesh.vertex_count(); ++v)
    if (std::abs(mesh.vertices(v, axis) - value) < 1e-9) found.push_back(v);
  return found;
}

RigidPath rigid(const Mesh& mesh, const std::vector<Index>& vertices, double degrees, const Eigen::Vector3d& axis,
                const Eigen::VectorXd& center, const Eigen::VectorXd& translation) {
  RigidPath path;
  path.vertices = vertices;
  path.rest = mesh.vertices(vertices, Eigen::all);
  path.angle = degrees * M_PI / 180.0;
  path.axis = axis;
  path.center = center;
  path.translation = translation;
  return path;
}

/// The panel of a flow result: the shape (tets: its boundary) coloured by isometric distortion.
RenderPanel panel_of(const std::string& title, const Mesh& rest, const FlowResult& result) {
  Mesh deformed = rest;
  deformed.vertices = result.positions;
  return element_panel(title, deformed, result.quality.isometric,
                       rest.is_tetrahedral() ? std::vector<Index>() : result.quality.flipped);
}

void run(const std::string& name, const Mesh& rest, const HandlePaths& paths, int steps, const std::string& out) {
  std::vector<RenderPanel> panels;
  for (const double beta : {0.0, 0.2, 0.4}) {
    // [snippet:fig3]
    FlowOptions options;
    options.norm.beta = beta;
    options.steps = steps;
    options.integrator = FlowIntegrator::rk4;
    options.solver = parse_solver_config("auto");
    const FlowResult result = continuous_deformation(rest, paths, options);
    // [/snippet:fig3]
    std::printf("%-10s beta %.1f: %3d steps, %4zu flips, isometric max %8.4g mean %.4g, %d analysis, %d factorisations, %.2f s\n",
                name.c_str(), beta, steps, result.quality.flipped.size(), result.quality.isometric_summary.max,
                result.quality.isometric_summary.mean, result.analyses, result.factorizations, result.seconds);
    char title[64];
    std::snprintf(title, sizeof title, "akap, beta = %.1f", beta);
    panels.push_back(panel_of(title, rest, result));
  }
  RenderOptions render;
  render.colorbar_label = "isometric distortion";
  render.low = 1.0;
  render_panels(out + "/fig3_" + name + ".png", panels, render);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : ".";
  const std::string data = argc > 2 ? argv[2] : "";
  try {
    std::filesystem::create_directories(out);
    {  // planar bar
      const Mesh bar = planar_grid(40, 10, 4.0, 1.0);
      HandlePaths paths;
      paths.dimension = 2;
      paths.rigid.push_back(rigid(bar, vertices_at(bar, 0, 0.0), 0.0, Eigen::Vector3d::UnitZ(), Eigen::Vector2d(0, 0.5),
                                  Eigen::Vector2d::Zero()));
      paths.rigid.push_back(rigid(bar, vertices_at(bar, 0, 4.0), 150.0, Eigen::Vector3d::UnitZ(), Eigen::Vector2d(4, 0.5),
                                  Eigen::Vector2d(-2.5, 1.5)));
      run("bar", bar, paths, 20, out);
    }
    {  // tet bar, twisted
      const Mesh bar = tet_box(16, 4, 4, 4.0, 1.0, 1.0);
      HandlePaths paths;
      paths.dimension = 3;
      paths.rigid.push_back(rigid(bar, vertices_at(bar, 0, 0.0), 0.0, Eigen::Vector3d::UnitX(),
                                  Eigen::Vector3d(0, 0.5, 0.5), Eigen::Vector3d::Zero()));
      paths.rigid.push_back(rigid(bar, vertices_at(bar, 0, 4.0), 120.0, Eigen::Vector3d::UnitX(),
                                  Eigen::Vector3d(4, 0.5, 0.5), Eigen::Vector3d::Zero()));
      run("tet_bar", bar, paths, 10, out);
    }
    if (!data.empty() && std::filesystem::exists(data + "/public/tet_bar.mesh")) {
      const Mesh bar = read_mesh(data + "/public/tet_bar.mesh").mesh;
      const Eigen::VectorXd lo = bar.vertices.colwise().minCoeff(), hi = bar.vertices.colwise().maxCoeff();
      Eigen::Index axis = 0;
      (hi - lo).maxCoeff(&axis);  // the long axis
      const double length = hi(axis) - lo(axis);
      std::vector<Index> left, right;
      for (Index v = 0; v < bar.vertex_count(); ++v) {
        if (bar.vertices(v, axis) < lo(axis) + 0.02 * length) left.push_back(v);
        if (bar.vertices(v, axis) > hi(axis) - 0.02 * length) right.push_back(v);
      }
      Eigen::Vector3d direction = Eigen::Vector3d::Zero();
      direction(axis) = 1;
      const Eigen::Vector3d mid = (lo + hi) / 2;
      Eigen::Vector3d right_centre = mid;
      right_centre(axis) = hi(axis);
      HandlePaths paths;
      paths.dimension = 3;
      paths.rigid.push_back(rigid(bar, left, 0.0, direction, mid, Eigen::Vector3d::Zero()));
      paths.rigid.push_back(rigid(bar, right, 120.0, direction, right_centre, Eigen::Vector3d::Zero()));
      run("tet_bar_real", bar, paths, 10, out);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
