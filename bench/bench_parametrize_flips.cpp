// Which parametrisation folds? LSCM, local/global ARAP (from LSCM, default pins) and SLIM (from a
// uniform Tutte map, one pin) on generated disks and on the real disks of the shared data:
// flips, isometric distortion max(s1, 1/s2) (max / mean), conformal distortion s1/s2 (max /
// mean), the symmetric Dirichlet energy per unit area (4 for an isometry; inf with a flip),
// iterations and time of parametrize().
//   sqe_bench_parametrize_flips [--tolerance T (1e-6)] [--max-iterations N (500)] [MESH ...]
// Without MESH: the generated disks and $SQE_DATA_DIR/public/disk_{camelhead.off,
// horse_cut.obj, cactus_cut.obj, mushroom.off} (those present). Prints a Markdown table
// (docs/surfaces.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "sqe/apps/parametrization.h"
#include "sqe/energies/arap_parametrization.h"
#include "sqe/energies/symmetric_dirichlet.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/mesh_validation.h"

namespace {

using namespace sqe;

struct Input {
  std::string name;
  Mesh mesh;
};

Mesh bumpy(int n) {
  Mesh m = planar_grid(n, n, 1.0, 1.0);
  m.vertices.conservativeResize(Eigen::NoChange, 3);
  for (Index v = 0; v < m.vertex_count(); ++v) {
    const double x = m.vertices(v, 0) - 0.5, y = m.vertices(v, 1) - 0.5;
    m.vertices(v, 2) = 0.4 * std::exp(-(x * x + y * y) / 0.02);  // a narrow tall bump
  }
  return m;
}

Mesh flat(int n) {
  Mesh m = planar_grid(n, n, 1.0, 1.0);
  m.vertices.conservativeResize(Eigen::NoChange, 3);
  m.vertices.col(2).setZero();
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  double tolerance = 1e-6;
  int max_iterations = 500;
  std::vector<std::string> paths;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--tolerance" && a + 1 < argc) tolerance = std::atof(argv[++a]);
    else if (arg == "--max-iterations" && a + 1 < argc) max_iterations = std::atoi(argv[++a]);
    else paths.push_back(arg);
  }
  std::vector<Input> inputs;
  if (paths.empty()) {
    inputs.push_back({"flat grid 16x16", flat(16)});
    inputs.push_back({"curved_patch(16, 1.5)", curved_patch(16, 1.5)});
    inputs.push_back({"curved_patch(32, 3)", curved_patch(32, 3.0)});
    inputs.push_back({"grid 40x40 + bump", bumpy(40)});
    const char* data = std::getenv("SQE_DATA_DIR");
    const std::string dir = std::string(data ? data : "../shared/data") + "/public/";
    for (const char* f : {"disk_camelhead.off", "disk_horse_cut.obj", "disk_cactus_cut.obj", "disk_mushroom.off"})
      if (std::filesystem::exists(dir + f)) paths.push_back(dir + f);
  }
  for (const std::string& p : paths) {
    Mesh m = read_mesh(p).mesh;
    validate_mesh(m, p);
    inputs.push_back({std::filesystem::path(p).filename().string(), m});
  }
  std::printf("| mesh | triangles | method | flips | iso max | iso mean | conf max | conf mean | E_SD / area | iterations | time s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Input& in : inputs) {
    const double area = element_measures(in.mesh).sum();
    for (const ParametrizeMethod method : {ParametrizeMethod::lscm, ParametrizeMethod::arap, ParametrizeMethod::slim}) {
      ParametrizeOptions options;
      options.method = method;
      options.iteration.tolerance = tolerance;
      options.iteration.max_iterations = max_iterations;
      const auto start = std::chrono::steady_clock::now();
      const ParametrizeResult r = parametrize(in.mesh, nullptr, options);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      // E_SD of every method's map, scale included (LSCM's default pins fix a chord length).
      const Eigen::VectorXd A = element_measures(in.mesh);
      double esd = 0.0;
      for (Index t = 0; t < in.mesh.element_count(); ++t)
        esd += A(t) * symmetric_dirichlet_density(uv_deformation_gradient(in.mesh, t, r.uv));
      esd /= area;
      std::printf("| %s | %ld | %s | %zu | %.4g | %.4g | %.4g | %.4g | %.5g | %d%s | %.3f |\n", in.name.c_str(),
                  static_cast<long>(in.mesh.element_count()), to_string(method).c_str(), r.flipped.size(),
                  r.distortion.isometric.max, r.distortion.isometric.mean, r.distortion.conformal.max,
                  r.distortion.conformal.mean, esd, r.iterations, r.converged ? "" : " (cap)", seconds);
      std::fflush(stdout);
    }
  }
  return 0;
}
