// Time to the Ceres optimum of planar ARAP against local/global ARAP to the same energy, at about
// 10k and 100k triangles, beta 0 (where local/global converges to that optimum) and beta 0.2
// (where it stops above it: the table says how far). Both start from the ASAP solution of the
// same beta and handles; the factorisation of local/global is counted in its time. Prints a table;
// `sqe_bench_references [max_triangles]`.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sqe/apps/planar_deformation.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/local_global.h"
#include "sqe/mesh_generators.h"
#include "sqe/references/ceres_minimizer.h"
#include "sqe/references/planar_arap_reference.h"
#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// A bar 2:1 with its left side held and its right side turned by 90 degrees and lifted.
sqe::HandleSet bend(const sqe::Mesh& bar, int nx, int ny) {
  sqe::HandleSet handles;
  std::vector<Eigen::RowVector2d> targets;
  for (int j = 0; j <= ny; ++j) {
    const sqe::Index left = j * (nx + 1), right = left + nx;
    handles.vertices.push_back(left);
    targets.push_back(bar.vertices.row(left));
    handles.vertices.push_back(right);
    const double y = bar.vertices(right, 1);
    targets.push_back(Eigen::RowVector2d(1.4 - y, 1.2));  // the right side, turned to horizontal
  }
  handles.positions.resize(static_cast<sqe::Index>(targets.size()), 2);
  for (size_t h = 0; h < targets.size(); ++h) handles.positions.row(static_cast<sqe::Index>(h)) = targets[h];
  return handles;
}

}  // namespace

int main(int argc, char** argv) {
  const long max_triangles = argc > 1 ? std::atol(argv[1]) : 100000;
  std::printf("%9s %5s | %10s %6s %9s | %10s %6s %9s | %8s %s\n", "triangles", "beta", "E ceres", "iters", "seconds",
              "E l/g", "iters", "seconds", "ratio", "(ceres / local-global time to the same energy)");
  for (const int nx : {100, 316}) {
    const int ny = nx / 2;
    if (2L * nx * ny > max_triangles * 11 / 10) continue;
    const sqe::Mesh bar = sqe::planar_grid(nx, ny, 2.0, 1.0);
    const sqe::HandleSet handles = bend(bar, nx, ny);
    for (const double beta : {0.0, 0.2}) {
      sqe::PlanarDeformOptions asap;
      asap.norm.beta = beta;
      asap.solver = sqe::parse_solver_config("cholmod");
      const Eigen::MatrixXd start = sqe::deform_planar(bar, handles, asap).result.positions;
      sqe::SmoothingNormOptions norm_options;
      norm_options.beta = beta;
      const sqe::SmoothingNorm norm(bar, norm_options);
      const sqe::VertexConstraints constraints = sqe::VertexConstraints::hard(handles.vertices);

      auto t = Clock::now();
      sqe::CeresOptions ceres_options;
      ceres_options.max_iterations = 500;
      const sqe::ReferenceResult ceres = sqe::minimize_with_ceres(sqe::PlanarArapResidual(bar), norm, constraints,
                                                                  handles.positions, Eigen::MatrixXd(), start, ceres_options);
      const double ceres_seconds = since(t);

      // Local/global until its energy is within 1e-6 of the Ceres optimum, or its own tolerance.
      t = Clock::now();
      const sqe::PlanarArapEnergy arap(bar);
      const sqe::EnergyMinimizer minimizer(arap, norm, constraints, sqe::parse_solver_config("cholmod"));
      sqe::LocalGlobalOptions iteration;
      iteration.tolerance = 1e-12;
      iteration.max_iterations = 3000;
      double reached_seconds = NAN;
      int reached_iterations = -1;
      iteration.on_iteration = [&](int k, double objective) {
        if (reached_iterations < 0 && objective <= ceres.energy * (1 + 1e-6)) {
          reached_seconds = since(t);
          reached_iterations = k;
        }
      };
      const sqe::LocalGlobalResult local_global =
          sqe::minimize_local_global(minimizer, start, handles.positions, Eigen::MatrixXd(), iteration);
      const double total = since(t);
      const bool reached = reached_iterations >= 0;
      std::printf("%9ld %5.2f | %10.6g %6d %9.3f | %10.6g %6d %9.3f | %8s %s\n", static_cast<long>(bar.element_count()),
                  beta, ceres.energy, ceres.iterations, ceres_seconds, local_global.result.energy,
                  reached ? reached_iterations : local_global.iterations, reached ? reached_seconds : total,
                  reached ? std::to_string(ceres_seconds / reached_seconds).substr(0, 6).c_str() : "-",
                  reached ? "" : "(local/global stops above the optimum: its energy / Ceres' at its own tolerance)");
      std::fflush(stdout);
    }
  }
  return 0;
}
