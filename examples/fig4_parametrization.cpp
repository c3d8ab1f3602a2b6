// Fig. 4 of the paper: LSCM of a disk with its boundary fixed and a few interior pins moved, and
// ARAP parametrisation with the same pins, for beta = 0 and beta > 0. Prints flips and
// distortion and writes the UV layouts (coloured by conformal distortion, flips in red).
// Usage: example_fig4 [OUT_DIR]
#include <cmath>
#include <Eigen/Geometry>
#include <cstdio>

#include "sqe/backends.h"
#include "sqe/apps/parametrization.h"
#include "sqe/errors.h"
#include "sqe/mesh_generators.h"
#include "sqe/render/render.h"
#include "sqe/topology.h"

int main(int argc, char** argv) {
  using namespace sqe;
  const std::string out = argc > 1 ? argv[1] : ".";
  try {
    // A gently curved 2 x 2 patch; its boundary stays where it projects, three interior pins move.
    const int n = 30;
    const Mesh surface = curved_patch(n, 0.15);
    HandleSet pins;
    const auto loops = boundary_loops(surface);
    pins.vertices = loops[0];
    const Index a = (n / 2) * (n + 1) + n / 4, b = (n / 2) * (n + 1) + 3 * n / 4, c = (3 * n / 4) * (n + 1) + n / 2;
    pins.vertices.insert(pins.vertices.end(), {a, b, c});
    pins.positions.resize(static_cast<Index>(pins.vertices.size()), 2);
    for (size_t k = 0; k < pins.vertices.size(); ++k) pins.positions.row(static_cast<Index>(k)) = surface.vertices.row(pins.vertices[k]).head<2>();
    // The interior pins turn by 40 degrees about the centre: a twist the fixed boundary resists.
    const Eigen::Matrix2d twist = Eigen::Rotation2Dd(40.0 * M_PI / 180.0).toRotationMatrix();
    for (int k = 0; k < 3; ++k) {
      const Index row = pins.positions.rows() - 3 + k;
      pins.positions.row(row) = (twist * pins.positions.row(row).transpose()).transpose();
    }

    std::printf("Fig. 4: %d vertices, %d triangles, %zu boundary pins, 3 interior pins turned by 40 degrees\n", surface.vertex_count(),
                surface.element_count(), pins.vertices.size() - 3);
    std::printf("%-6s %-5s %6s %12s %12s %12s %12s\n", "method", "beta", "flips", "conf. mean", "conf. max", "area mean",
                "iso. max");
    std::vector<RenderPanel> panels;
    for (const char* method : {"lscm", "arap"})
      for (const double beta : {0.0, 0.01, 0.03, 0.1, 0.3}) {
        // [snippet:fig4]
        ParametrizeOptions options;
        options.method = parse_name<ParametrizeMethod>(method);
        options.norm.beta = beta;
        options.iteration.iterations = 50;
        const ParametrizeResult r = parametrize(surface, &pins, options);
        // [/snippet:fig4]
        std::printf("%-6s %-5.2f %6zu %12.5g %12.5g %12.5g %12.5g\n", method, beta, r.flipped.size(),
                    r.distortion.conformal.mean, r.distortion.conformal.max, r.distortion.area.mean,
                    r.distortion.isometric.max);
        if (beta != 0.0 && beta != 0.3) continue;  // the figure shows the two ends
        RenderPanel panel;
        char title[64];
        std::snprintf(title, sizeof title, "%s, beta = %.1f", method, beta);
        panel.title = title;
        panel.mesh = surface;
        panel.mesh.vertices = r.uv;
        panel.values = r.distortion.conformal_per_element;
        panel.handles = {a, b, c};
        panel.flipped = r.flipped;
        panels.push_back(panel);
      }
    RenderOptions render;
    render.panel_width = 320;
    render.panel_height = 340;
    render.colorbar_label = "conformal distortion";
    render.low = 1.0;
    render_panels(out + "/fig4_parametrization.png", panels, render);
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
