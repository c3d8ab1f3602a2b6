// Stages of the pipeline on generated planar grids (10k to 1M triangles), ASAP (n = 4, coupled):
// assembly of E, of W_n and of E^T W_n E (1 thread vs all), factorisation and solve for every
// backend, beta = 0 vs beta = 0.4; and the local step of ARAP (1 thread vs all): planar ARAP's
// rotation per triangle on the same grids, spokes-and-rims' rotation per vertex on a torus of
// as many triangles. Run: ./build/bench/sqe_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

#include "sqe/assembly.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energies/spokes_rims_arap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/mesh_generators.h"
#include "sqe/parallelism.h"

namespace {

using namespace sqe;

/// A square grid with about `triangles` triangles, its ASAP energy and four corner handles.
struct Scene {
  int side;
  Mesh mesh;
  std::unique_ptr<AsapEnergy> energy;
  std::vector<Index> handles;
  Eigen::MatrixXd handle_positions;
};

const Scene& scene(long triangles) {
  static std::map<long, std::unique_ptr<Scene>> cache;
  auto& entry = cache[triangles];
  if (!entry) {
    entry = std::make_unique<Scene>();
    entry->side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
    const int n = entry->side;
    entry->mesh = planar_grid(n, n, 1.0, 1.0);
    entry->energy = std::make_unique<AsapEnergy>(entry->mesh);
    entry->handles = {0, n, n * (n + 1), n * (n + 1) + n};
    entry->handle_positions.resize(4, 2);
    entry->handle_positions << 0, 0, 1, 0, 0.2, 1.3, 1.4, 0.9;
  }
  return *entry;
}

void set_counters(benchmark::State& state, const Scene& s) {
  state.counters["triangles"] = static_cast<double>(s.mesh.element_count());
  state.counters["unknowns"] = 2.0 * s.mesh.vertex_count();
}

void assemble_E(benchmark::State& state, long triangles, int threads) {
  const Scene& s = scene(triangles);
  const ThreadLimit limit(threads);
  for (auto _ : state) benchmark::DoNotOptimize(assemble_operator(*s.energy));
  set_counters(state, s);
}

void build_Wn(benchmark::State& state, long triangles, int threads) {
  const Scene& s = scene(triangles);
  const ThreadLimit limit(threads);
  for (auto _ : state) {
    const SmoothingNorm norm(s.mesh, {0.4, {}, false});
    benchmark::DoNotOptimize(norm.matrix(4));
  }
  set_counters(state, s);
}

/// A smooth map that is not a similarity anywhere: every element gets its own rotation.
Eigen::MatrixXd bent(const Eigen::MatrixXd& x) {
  Eigen::MatrixXd y = x;
  for (Index v = 0; v < x.rows(); ++v) {
    y(v, 0) += 0.3 * std::sin(3.0 * x(v, 1));
    y(v, 1) += 0.2 * x(v, 0) * x(v, 0);
  }
  return y;
}

/// One local step: the targets of a state (one rotation fit per triangle), what every ARAP
/// iteration computes before its back-substitution.
void local_step_planar(benchmark::State& state, long triangles, int threads) {
  const Scene& s = scene(triangles);
  static std::map<long, std::unique_ptr<PlanarArapEnergy>> energies;
  auto& energy = energies[triangles];
  if (!energy) energy = std::make_unique<PlanarArapEnergy>(s.mesh);
  const Eigen::MatrixXd x = bent(s.mesh.vertices);
  const ThreadLimit limit(threads);
  for (auto _ : state) benchmark::DoNotOptimize(assemble_target(*energy, x));
  set_counters(state, s);
}

/// The same for spokes-and-rims surface ARAP (one rotation fit per vertex, read by the
/// triangles around it) on a torus of about `triangles` triangles.
void local_step_spokes(benchmark::State& state, long triangles, int threads) {
  static std::map<long, std::unique_ptr<SpokesAndRimsArapEnergy>> energies;
  auto& energy = energies[triangles];
  const int side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  if (!energy) energy = std::make_unique<SpokesAndRimsArapEnergy>(torus(side, side));
  const Eigen::MatrixXd x = bent(energy->mesh().vertices);
  const ThreadLimit limit(threads);
  for (auto _ : state) benchmark::DoNotOptimize(assemble_target(*energy, x));
  state.counters["triangles"] = static_cast<double>(energy->mesh().element_count());
}

void normal_matrix(benchmark::State& state, long triangles, double beta) {
  const Scene& s = scene(triangles);
  const RowMatrix E = assemble_operator(*s.energy);
  const SmoothingNorm norm(s.mesh, {beta, {}, false});
  SparseMatrix Q;
  for (auto _ : state) benchmark::DoNotOptimize(Q = norm.normal_matrix(E));
  set_counters(state, s);
  state.counters["nnz(EtWE)"] = static_cast<double>(Q.nonZeros());
}

/// Factorisation: E^T W_n E, elimination and the backend's analyze + factorize.
void factorize(benchmark::State& state, long triangles, double beta, const std::string& solver) {
  const Scene& s = scene(triangles);
  const RowMatrix E = assemble_operator(*s.energy);
  const SmoothingNorm norm(s.mesh, {beta, {}, false});
  Constraints constraints;
  for (Index v : s.handles) constraints.hard.insert(constraints.hard.end(), {2 * v, 2 * v + 1});
  for (auto _ : state) {
    const QuadraticProblem problem(E, norm, constraints, parse_solver_config(solver));
    if (!problem.factorization_status().success) state.SkipWithError(problem.factorization_status().message.c_str());
  }
  set_counters(state, s);
}

/// One solve with new handle positions on a kept factorisation.
void solve(benchmark::State& state, long triangles, double beta, const std::string& solver) {
  const Scene& s = scene(triangles);
  const SmoothingNorm norm(s.mesh, {beta, {}, false});
  SolverOptions options = parse_solver_config(solver);
  options.iterative.warm_start = false;  // every iteration solves from scratch
  options.iterative.tolerance = 1e-10;
  options.iterative.max_iterations = 100000;
  const EnergyMinimizer minimizer(*s.energy, norm, {s.handles, {}, {}}, options);
  int iterations = 0;
  for (auto _ : state) {
    const MinimizerResult r = minimizer.solve(s.handle_positions);
    if (!r.status.success) state.SkipWithError(r.status.message.c_str());
    iterations = r.status.iterations;
  }
  set_counters(state, s);
  if (iterations) state.counters["cg_iterations"] = iterations;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const int all = 0;
  const std::vector<long> sizes = {10000, 100000, 1000000};
  for (long t : sizes)
    for (int threads : {1, all}) {
      const std::string suffix = "/" + std::to_string(t) + "/threads:" + (threads ? std::to_string(threads) : "all");
      benchmark::RegisterBenchmark(("assemble_E" + suffix).c_str(), assemble_E, t, threads)->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("build_Wn" + suffix).c_str(), build_Wn, t, threads)->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("local_step/planar_arap" + suffix).c_str(), local_step_planar, t, threads)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("local_step/spokes_rims" + suffix).c_str(), local_step_spokes, t, threads)
          ->Unit(benchmark::kMillisecond);
    }
  for (long t : sizes)
    for (double beta : {0.0, 0.4}) {
      const std::string suffix = "/" + std::to_string(t) + "/beta:" + (beta == 0.0 ? "0" : "0.4");
      benchmark::RegisterBenchmark(("EtWE" + suffix).c_str(), normal_matrix, t, beta)->Unit(benchmark::kMillisecond);
      for (const std::string solver : {"ldlt", "cholmod", "cg"}) {
        // CG needs thousands of iterations on these systems (four point handles; counts in
        // docs/benchmarks.md): at 1M it would run for hours, so it runs up to 100k only.
        if (solver == "cg" && t >= 1000000) continue;
        // Simplicial LDLT at 1M triangles takes minutes: one iteration.
        const int repeats = t >= 1000000 ? 1 : 0;
        auto* f = benchmark::RegisterBenchmark(("factorize/" + solver + suffix).c_str(), factorize, t, beta, solver);
        auto* s = benchmark::RegisterBenchmark(("solve/" + solver + suffix).c_str(), solve, t, beta, solver);
        f->Unit(benchmark::kMillisecond);
        s->Unit(benchmark::kMillisecond);
        if (repeats) {
          f->Iterations(repeats);
          s->Iterations(repeats);
        }
      }
    }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
