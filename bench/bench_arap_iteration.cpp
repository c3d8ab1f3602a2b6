// Time per local/global iteration (local step + global step, the factorisation excluded) of the
// three ARAP energies at about 20k and 160k triangles, for beta 0 and 0.2. Prints a table;
// `sqe_bench_arap_iteration [repeats]`. Uses only calls that builds without <sqe/sqe.h> have too,
// so that one source times two builds side by side (a before / after comparison).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#if __has_include("sqe/sqe.h")
#include "sqe/sqe.h"
#else
#include "sqe/energies/parametrization.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energies/surface_energies.h"
#include "sqe/energy_minimizer.h"
#include "sqe/local_global.h"
#include "sqe/mesh_generators.h"
#endif

namespace {

using Clock = std::chrono::steady_clock;

struct Case {
  std::string name;
  const sqe::Energy* energy;
  sqe::Mesh mesh;
  std::vector<sqe::Index> handles;
  Eigen::MatrixXd targets;  // |handles| x d
  Eigen::MatrixXd start;    // |V| x d
};

/// Median seconds per iteration over `repeats` runs of `iterations` local/global steps.
double seconds_per_iteration(const Case& c, double beta, int repeats, int iterations) {
  sqe::SmoothingNormOptions options;
  options.beta = beta;
  const sqe::SmoothingNorm norm(c.mesh, options);
  sqe::VertexConstraints constraints;
  constraints.hard_vertices = c.handles;
  const sqe::EnergyMinimizer minimizer(*c.energy, norm, constraints, sqe::parse_solver_config("cholmod"));
  sqe::LocalGlobalOptions fixed;
  fixed.iterations = 1;
  sqe::minimize_local_global(minimizer, c.start, c.targets, Eigen::MatrixXd(), fixed);  // warm-up
  fixed.iterations = iterations;
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    const auto result = sqe::minimize_local_global(minimizer, c.start, c.targets, Eigen::MatrixXd(), fixed);
    times.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / iterations);
    if (!result.result.status.success) {
      std::fprintf(stderr, "%s: %s\n", c.name.c_str(), result.result.status.message.c_str());
      std::exit(1);
    }
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

/// Handles: the vertices with the smallest x stay, those with the largest x move by `shift`.
void end_handles(const sqe::Mesh& mesh, const Eigen::RowVectorXd& shift, std::vector<sqe::Index>& handles,
                 Eigen::MatrixXd& targets, int dims) {
  const double lo = mesh.vertices.col(0).minCoeff(), hi = mesh.vertices.col(0).maxCoeff();
  std::vector<Eigen::RowVectorXd> rows;
  for (sqe::Index v = 0; v < mesh.vertex_count(); ++v) {
    const double x = mesh.vertices(v, 0);
    if (x <= lo + 1e-9 || x >= hi - 1e-9) {
      handles.push_back(v);
      Eigen::RowVectorXd p = mesh.vertices.row(v).head(dims);
      if (x >= hi - 1e-9) p += shift;
      rows.push_back(p);
    }
  }
  targets.resize(static_cast<sqe::Index>(rows.size()), dims);
  for (size_t i = 0; i < rows.size(); ++i) targets.row(static_cast<sqe::Index>(i)) = rows[i];
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 3;
  const int iterations = 5;
  std::printf("%-22s %9s %12s %12s\n", "case", "triangles", "beta 0 (ms)", "beta 0.2 (ms)");
  for (int n : {100, 283}) {  // 2 n^2 triangles: 20k, 160k
    // Planar ARAP: a square, right side pulled up and out.
    const sqe::Mesh plate = sqe::planar_grid(n, n, 1.0, 1.0);
    const sqe::PlanarArapEnergy planar(plate);
    Case p{"planar arap", &planar, plate, {}, {}, plate.vertices};
    end_handles(plate, Eigen::RowVector2d(0.3, 0.4), p.handles, p.targets, 2);
    // Surface ARAP: a paraboloid cap, right rim lifted.
    const sqe::Mesh cap = sqe::curved_patch(n, 0.3);
    const sqe::SurfaceArapEnergy surface(cap);
    Case s{"surface arap", &surface, cap, {}, {}, cap.vertices};
    end_handles(cap, Eigen::RowVector3d(0.0, 0.2, 0.5), s.handles, s.targets, 3);
    // ARAP parametrisation of the cap from its projection, one pin (vertex 0).
    const sqe::ArapParametrizationEnergy param(cap);
    Case u{"arap parametrization", &param, cap, {0}, cap.vertices.row(0).head(2), cap.vertices.leftCols(2)};
    for (const Case* c : {&p, &s, &u}) {
      const double b0 = seconds_per_iteration(*c, 0.0, repeats, iterations);
      const double b2 = seconds_per_iteration(*c, 0.2, repeats, iterations);
      std::printf("%-22s %9d %12.2f %12.2f\n", c->name.c_str(), static_cast<int>(c->mesh.element_count()), 1e3 * b0,
                  1e3 * b2);
      std::fflush(stdout);
    }
  }
  return 0;
}
