// The cost `--beta auto` saves: a trial at a new beta refactorises a kept EnergyMinimizer with
// the new W_n (EnergyMinimizer::refactorize(norm): the symbolic analysis of the first beta > 0 is
// kept) instead of building a new minimizer (assembly of E, analysis, factorisation). ASAP on a
// planar grid (10k and 160k triangles), betas 0.05 0.1 0.2 0.4 0.8 0.6 0.5; prints the seconds
// per trial of both and the analysis counts. Usage: sqe_bench_beta_refactorize [solver]
#include <chrono>
#include <cstdio>
#include <iterator>
#include <memory>
#include <string>

#include "sqe/backends.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energy_minimizer.h"
#include "sqe/mesh_generators.h"

int main(int argc, char** argv) {
  using namespace sqe;
  const std::string solver_name = argc > 1 ? argv[1] : "auto";
  const SolverOptions solver = parse_solver_config(solver_name);
  const double betas[] = {0.05, 0.1, 0.2, 0.4, 0.8, 0.6, 0.5};
  std::printf("%-10s %10s %8s %14s %14s %10s %10s\n", "triangles", "solver", "trials", "kept [s/trial]",
              "fresh [s/trial]", "kept an.", "fresh an.");
  for (const int n : {100, 400}) {
    const Mesh mesh = planar_grid(n, n / 2, 2.0, 1.0);
    const AsapEnergy asap(mesh);
    const Index corner = n, far = (n / 2) * (n + 1);
    const VertexConstraints handles = VertexConstraints::hard({0, corner, far});
    Eigen::MatrixXd targets(3, 2);
    targets << 0, 0, 2.5, 0.3, -0.2, 1.1;
    auto norm_of = [&](double beta) {
      SmoothingNormOptions o;
      o.beta = beta;
      return std::make_unique<SmoothingNorm>(mesh, o);
    };
    std::unique_ptr<SmoothingNorm> kept_norm = norm_of(0.01);
    EnergyMinimizer kept(asap, *kept_norm, handles, solver);
    double kept_seconds = 0, fresh_seconds = 0;
    int fresh_analyses = 0;
    for (const double beta : betas) {
      std::unique_ptr<SmoothingNorm> norm = norm_of(beta);
      auto start = std::chrono::steady_clock::now();
      kept.refactorize(*norm);
      const MinimizerResult a = kept.solve(targets);
      kept_seconds += seconds_since(start);
      kept_norm = std::move(norm);
      start = std::chrono::steady_clock::now();
      const EnergyMinimizer fresh(asap, *kept_norm, handles, solver);
      const MinimizerResult b = fresh.solve(targets);
      fresh_seconds += seconds_since(start);
      fresh_analyses += fresh.problem().analysis_count();
      if ((a.positions - b.positions).cwiseAbs().maxCoeff() > 1e-9) std::printf("MISMATCH at beta %g\n", beta);
    }
    const int trials = static_cast<int>(std::size(betas));
    std::printf("%-10ld %10s %8d %14.4f %14.4f %10d %10d\n", static_cast<long>(mesh.element_count()), solver_name.c_str(),
                trials, kept_seconds / trials, fresh_seconds / trials, kept.problem().analysis_count(), fresh_analyses);
    std::fflush(stdout);
  }
  return 0;
}
