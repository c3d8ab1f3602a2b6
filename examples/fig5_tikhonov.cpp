// Fig. 5 of the paper: Tikhonov regularisation (first and second order, on the solution u and on
// the displacement d = u - x) against energy smoothness, for ASAP at beta in {0.25, 0.5}.
// Usage: example_fig5 [SHARED_DATA_DIR] [OUT_DIR]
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
    std::printf("Fig. 5 on the %s (ASAP)\n", scene.name.c_str());
    examples::print_header();
    PlanarDeformOptions options;
    options.regularizer = Regularizer::none;
    const PlanarDeformResult plain = deform_planar(scene.mesh, scene.handles, options);
    examples::print_row("none", 0.0, plain);
    for (double beta : {0.25, 0.5}) {
      std::vector<RenderPanel> panels;
      for (const char* regularizer : {"energy-smoothness", "tikhonov-u1", "tikhonov-u2", "tikhonov-d1", "tikhonov-d2"}) {
        options.norm.beta = beta;
        options.regularizer = parse_name<Regularizer>(regularizer);
        const PlanarDeformResult r = deform_planar(scene.mesh, scene.handles, options);
        examples::print_row(regularizer, beta, r);
        char title[64];
        std::snprintf(title, sizeof title, "%s, beta = %.2f", regularizer, beta);
        panels.push_back(examples::panel_of(title, scene.mesh, scene.handles, r));
      }
      char name[64];
      std::snprintf(name, sizeof name, "/fig5_%s_beta%.2f.png", scene.name.c_str(), beta);
      RenderOptions render;
      render.panel_width = 300;
      render.panel_height = 340;
      render_panels(out + name, panels, render);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
