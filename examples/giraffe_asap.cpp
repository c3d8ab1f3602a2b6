// ASAP on the paper authors' giraffe with their eight handles, for their betas, compared with
// their MATLAB solutions. Needs ../shared/data (pass its path as the first argument).
#include <cstdio>
#include <fstream>

#include "sqe/backends.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/errors.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energy_minimizer.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SHARED_DATA_DIR\n", argv[0]);
    return 2;
  }
  const std::string data = argv[1];
  try {
    // [snippet:giraffe]
    const sqe::Mesh rest = sqe::to_planar(sqe::read_mesh(data + "/public/planar_giraffe.off").mesh);
    sqe::validate_mesh(rest, "giraffe");
    const sqe::HandleSet handles = sqe::read_handles(data + "/reference/giraffe/handles.txt", rest.vertex_count(), 2);
    const sqe::AsapEnergy asap(rest);
    std::printf("%-6s %12s %12s %6s %16s\n", "beta", "E_P", "E_R", "flips", "max |u - ref|");
    for (const char* beta : {"0", "0.2", "0.33", "0.4"}) {
      sqe::SmoothingNormOptions options;
      options.beta = std::stod(beta);
      const sqe::SmoothingNorm norm(rest, options);
      const sqe::EnergyMinimizer minimizer(asap, norm, sqe::VertexConstraints::of(handles));
      const sqe::MinimizerResult r = minimizer.solve(handles.positions);
      // [/snippet:giraffe]
      std::ifstream ref(data + "/reference/giraffe/beta" + beta + "-asap.txt");
      double worst = 0.0, x, y;
      for (sqe::Index v = 0; v < rest.vertex_count() && ref >> x >> y; ++v)
        worst = std::max(worst, (r.positions.row(v) - Eigen::RowVector2d(x, y)).norm());
      std::printf("%-6s %12.6g %12.6g %6zu %16.3e\n", beta, r.integral_energy, r.variation_energy,
                  sqe::flipped_triangles(rest, r.positions).size(), worst);
    }
  } catch (const sqe::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
