// Fig. 2 of the paper: ARAP surface deformation with a fixed region and one moved vertex, the
// moved vertex as a hard or a soft handle, beta = 0 against beta > 0. Uses a bumpy patch the
// project generates. Prints the metrics and writes a side view of the four results.
// Usage: example_fig2 [OUT_DIR]
#include <cmath>
#include <cstdio>

#include "sqe/backends.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/errors.h"
#include "sqe/mesh_generators.h"
#include "sqe/mesh_validation.h"
#include "sqe/render/render.h"

int main(int argc, char** argv) {
  using namespace sqe;
  const std::string out = argc > 1 ? argv[1] : ".";
  try {
    // A 2 x 2 patch with bumps, fixed on its left quarter; the vertex at (0.7, 0) pulled up.
    Mesh surface = curved_patch(28, 0.0);
    for (Index v = 0; v < surface.vertex_count(); ++v)
      surface.vertices(v, 2) = 0.08 * std::sin(4.0 * surface.vertices(v, 0)) * std::cos(3.0 * surface.vertices(v, 1));
    validate_mesh(surface, "patch");
    HandleSet fixed, moved;
    Index pulled = 0;
    for (Index v = 0; v < surface.vertex_count(); ++v) {
      if (surface.vertices(v, 0) < -0.5) fixed.vertices.push_back(v);
      if ((surface.vertices.row(v) - Eigen::RowVector3d(0.7, 0.0, surface.vertices(v, 2))).norm() <
          (surface.vertices.row(pulled) - Eigen::RowVector3d(0.7, 0.0, surface.vertices(pulled, 2))).norm())
        pulled = v;
    }
    fixed.positions.resize(static_cast<Index>(fixed.vertices.size()), 3);
    for (size_t k = 0; k < fixed.vertices.size(); ++k) fixed.positions.row(static_cast<Index>(k)) = surface.vertices.row(fixed.vertices[k]);
    moved.vertices = {pulled};
    moved.positions = surface.vertices.row(pulled) + Eigen::RowVector3d(0.0, 0.0, 0.9);

    std::printf("Fig. 2: %d vertices, %d triangles, %zu fixed vertices, vertex %d pulled up by 0.9\n",
                surface.vertex_count(), surface.element_count(), fixed.vertices.size(), pulled);
    std::printf("%-6s %-5s %12s %12s %6s %16s %10s\n", "handle", "beta", "E_P", "E_R", "flips", "handle residual", "height");
    std::vector<RenderPanel> panels;
    for (const bool hard : {true, false})
      for (const double beta : {0.0, 0.3}) {
        // [snippet:fig2]
        HandleSet hard_handles = fixed, soft_handles;
        if (hard) {
          hard_handles.vertices.push_back(pulled);
          hard_handles.positions.conservativeResize(hard_handles.positions.rows() + 1, 3);
          hard_handles.positions.bottomRows(1) = moved.positions;
        } else {
          soft_handles = moved;
        }
        SurfaceDeformOptions options;
        options.norm.beta = beta;
        options.soft_weight = 10.0;
        options.iteration.iterations = 60;
        const SurfaceDeformResult r = deform_surface(surface, hard_handles, soft_handles, options);
        // [/snippet:fig2]
        const auto flips = surface_flipped_triangles(surface, r.result.positions);
        std::printf("%-6s %-5.1f %12.5g %12.5g %6zu %16.4g %10.4f\n", hard ? "hard" : "soft", beta, r.result.integral_energy,
                    r.result.variation_energy, flips.size(), r.max_handle_residual, r.result.positions(pulled, 2));
        // Oblique view: x to the right, z up, y receding; painted from the back to the front.
        RenderPanel panel;
        char title[64];
        std::snprintf(title, sizeof title, "%s handle, beta = %.1f", hard ? "hard" : "soft", beta);
        panel.title = title;
        panel.mesh = surface;
        panel.mesh.vertices.resize(surface.vertex_count(), 2);
        panel.mesh.vertices.col(0) = r.result.positions.col(0) + 0.45 * r.result.positions.col(1);
        panel.mesh.vertices.col(1) = r.result.positions.col(2) + 0.45 * r.result.positions.col(1);
        panel.values = r.result.element_energy.cwiseQuotient(element_measures(surface));
        panel.depth.resize(surface.element_count());
        for (Index t = 0; t < surface.element_count(); ++t)
          panel.depth(t) = -(r.result.positions(surface.elements(t, 0), 1) + r.result.positions(surface.elements(t, 1), 1) +
                             r.result.positions(surface.elements(t, 2), 1));
        panel.handles = {pulled};
        panel.flipped = flips;
        panels.push_back(panel);
      }
    RenderOptions render;
    render.panel_width = 340;
    render.panel_height = 300;
    render_panels(out + "/fig2_surface.png", panels, render);
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
