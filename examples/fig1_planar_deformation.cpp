// Fig. 1 of the paper: ASAP, LARAP and ARAP for beta in {0, 0.2, 0.4}. Prints flips, energies and
// distortion, and writes one figure per energy (three betas side by side).
// Usage: example_fig1 [SHARED_DATA_DIR] [OUT_DIR]
#include <cstdio>

#include "example_scenes.h"
#include "sqe/backends.h"
#include "sqe/errors.h"

int main(int argc, char** argv) {
  using namespace sqe;
  const std::string data = argc > 1 ? argv[1] : "";
  const std::string out = argc > 2 ? argv[2] : ".";
  try {
    const examples::Scene scene = examples::load_scene(data);
    std::printf("Fig. 1 on the %s: %d vertices, %d triangles, %zu handles\n", scene.name.c_str(),
                scene.mesh.vertex_count(), scene.mesh.element_count(), scene.handles.vertices.size());
    examples::print_header();
    for (const char* energy : {"asap", "larap", "arap"}) {
      std::vector<RenderPanel> panels;
      for (double beta : {0.0, 0.2, 0.4}) {
        // [snippet:fig1]
        PlanarDeformOptions options;
        options.energy = energy;
        options.norm.beta = beta;
        options.iteration.iterations = 14;  // arap: ASAP start + 14 steps, as the authors' demo
        const PlanarDeformResult r = deform_planar(scene.mesh, scene.handles, options);
        // [/snippet:fig1]
        examples::print_row(energy, beta, r);
        char title[64];
        std::snprintf(title, sizeof title, "%s, beta = %.1f", energy, beta);
        panels.push_back(examples::panel_of(title, scene.mesh, scene.handles, r));
      }
      render_panels(out + "/fig1_" + scene.name + "_" + energy + ".png", panels);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
