// What evaluating only the states the stopping rule needs saves (LocalGlobalOptions::
// evaluate_every_iteration): 10 steps of surface arap-spokes and arap on a mesh file (default
// closed_nefertiti_100k.obj of SQE_DATA_DIR) and of volume ARAP on a generated 96k-tet box, beta 0,
// every state evaluated against the default (start and end). Interleaved rounds; medians of the
// per-round ratios of the local/global time (assembly + solve: the local steps, evaluations and
// back-substitutions; the set-up excluded), and the two runs' positions compared bit for bit.
//   sqe_bench_energy_evaluation [rounds=5] [surface mesh]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sqe/apps/surface_deformation.h"
#include "sqe/apps/volume_deformation.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"

namespace {

using namespace sqe;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The lowest and highest 10 % of the vertices along x: fixed, and moved by 0.2 of the extent.
HandleSet end_handles(const Mesh& mesh) {
  const double low = mesh.vertices.col(0).minCoeff(), extent = mesh.vertices.col(0).maxCoeff() - low;
  HandleSet h;
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    const double t = (mesh.vertices(v, 0) - low) / extent;
    if (t < 0.1 || t > 0.9) h.vertices.push_back(v);
  }
  h.positions = mesh.vertices(h.vertices, Eigen::all);
  for (Index k = 0; k < h.positions.rows(); ++k)
    if (h.positions(k, 0) > low + 0.5 * extent) h.positions(k, 1) += 0.2 * extent;
  return h;
}

template <class Run>
void compare(const char* what, const Run& run, int rounds) {
  std::vector<double> every, needed, ratio;
  bool same = true;
  for (int r = 0; r < rounds; ++r) {
    const SolveSummary a = run(true), b = run(false);
    const double ta = a.times.assembly + a.times.solve, tb = b.times.assembly + b.times.solve;
    every.push_back(ta);
    needed.push_back(tb);
    ratio.push_back(tb / ta);
    same = same && a.result.positions == b.result.positions;
  }
  std::printf("%-28s every state %.3f s, start and end %.3f s, ratio %.3f, positions %s\n", what, median(every),
              median(needed), median(ratio), same ? "the same bits" : "DIFFERENT");
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 5;
  const char* data = std::getenv("SQE_DATA_DIR");
  const std::string path = argc > 2 ? argv[2] : std::string(data ? data : ".") + "/public/closed_nefertiti_100k.obj";
  const Mesh surface = read_mesh(path).mesh;
  const HandleSet handles = end_handles(surface);
  for (const char* energy : {"arap-spokes", "arap"}) {
    compare(
        (std::string("surface ") + energy).c_str(),
        [&](bool every) {
          SurfaceDeformOptions o;
          o.energy = energy;
          o.iteration.iterations = 10;
          o.iteration.evaluate_every_iteration = every;
          SolveSummary s = deform_surface(surface, handles, {}, o);
          return s;
        },
        rounds);
  }
  const Mesh box = tet_box(40, 20, 20, 2.0, 1.0, 1.0);
  const HandleSet pins = end_handles(box);
  compare(
      "tet box 96k arap",
      [&](bool every) {
        VolumeDeformOptions o;
        o.iteration.iterations = 10;
        o.iteration.evaluate_every_iteration = every;
        SolveSummary s = deform_volume(box, pins, {}, o);
        return s;
      },
      rounds);
  return 0;
}
