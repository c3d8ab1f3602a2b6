#pragma once
// Scenes shared by the figure examples: the paper authors' giraffe when the shared data folder is
// given, otherwise a bar the project generates itself.
#include <cstdio>
#include <fstream>
#include <string>

#include "sqe/backends.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/io/handles_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/render/render.h"

namespace sqe::examples {

struct Scene {
  std::string name;
  Mesh mesh;
  HandleSet handles;
};

/// The giraffe of ../shared/data (data_dir non-empty and present) or the generated bar.
inline Scene load_scene(const std::string& data_dir) {
  Scene scene;
  const std::string giraffe = data_dir + "/public/planar_giraffe.off";
  if (!data_dir.empty() && std::ifstream(giraffe)) {
    scene.name = "giraffe";
    scene.mesh = to_planar(read_mesh(giraffe).mesh);
    scene.handles = read_handles(data_dir + "/reference/giraffe/handles.txt", scene.mesh.vertex_count(), 2);
  } else {
    scene.name = "bar";
    const int nx = 48, ny = 6;
    scene.mesh = planar_grid(nx, ny, 8.0, 1.0);
    scene.handles.vertices = {0, ny * (nx + 1), nx, ny * (nx + 1) + nx, ny * (nx + 1) + nx / 2};
    scene.handles.positions.resize(5, 2);
    scene.handles.positions << 0, 0, 0, 1, 6.0, 3.2, 5.0, 3.6, 4.0, -0.6;  // bend and pull the top down
  }
  validate_mesh(scene.mesh, scene.name);
  return scene;
}

inline void print_header() {
  std::printf("%-22s %6s %5s %12s %12s %12s %12s %12s\n", "method", "beta", "flips", "E_P", "E_R", "conf. max",
              "iso. mean", "iso. max");
}

inline void print_row(const std::string& method, double beta, const PlanarDeformResult& r) {
  std::printf("%-22s %6.3g %5zu %12.5g %12.5g %12.5g %12.5g %12.5g\n", method.c_str(), beta, r.flipped.size(),
              r.result.integral_energy, r.result.variation_energy, r.distortion.conformal.max, r.distortion.isometric.mean,
              r.distortion.isometric.max);
}

/// A panel of a result: the deformed mesh coloured by energy density.
inline RenderPanel panel_of(const std::string& title, const Mesh& rest, const HandleSet& handles, const PlanarDeformResult& r) {
  RenderPanel panel;
  panel.title = title;
  panel.mesh = rest;
  panel.mesh.vertices = r.result.positions;
  panel.values = r.result.element_energy.cwiseQuotient(element_measures(rest));
  panel.handles = handles.vertices;
  panel.flipped = r.flipped;
  return panel;
}

}  // namespace sqe::examples
