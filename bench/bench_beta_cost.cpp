// What beta > 0 costs on planar ASAP (n = 4, coupled, four corner handles) with CHOLMOD, on
// planar_grid squares of about 250k and 1M triangles. Three tables:
//   1. E^T W_n E: through D_n E (formed, then a weighted Gram product: the baseline), the direct
//      build (SmoothedNormalMatrix) and the in-place refill of a flow step; beta 0 and 0.4.
//   2. CHOLMOD orderings (default, amd, metis, nesdis) on the free block QuadraticProblem
//      factorises (ASAP's cancelling u-v couplings left out, where the library names them):
//      nnz(L), flops, analyse and factorise times (CHOLMOD called directly, as the cholmod
//      backend calls it).
//   3. The whole run through the library: assemble E, build W_n, QuadraticProblem with the
//      cholmod backend (E^T W_n E, elimination, analyse, factorise), one solve; and its beta 0.4 /
//      beta 0 ratio; "+all" rows keep ASAP's cancelling u-v couplings in the factorised block.
// `sqe_bench_beta_cost [--repeats R] [--threads T] [--tables 123] [triangles ...]` (defaults: 3,
// all, 123, 250000). Times are wall seconds with process CPU seconds in parentheses (the machine
// is shared: CPU time is the steadier one).
// The refill column and the cancelling couplings are compiled in only where the library has
// them (__has_include), so that one source times two builds side by side.
#include <Eigen/CholmodSupport>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "sqe/sqe.h"
#if __has_include("sqe/smoothed_normal_matrix.h")
#define SQE_HAS_REFILL 1
#endif
#if __has_include("sqe/cancelling_couplings.h")
#define SQE_HAS_CANCELLING 1
#endif

namespace {

using namespace sqe;
using Clock = std::chrono::steady_clock;

/// Process CPU time (all threads), less sensitive than wall time to other processes on a
/// shared machine.
double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Time {
  double wall = 0, cpu = 0;
};

/// Medians of wall and CPU time over `repeats` calls.
template <class F>
Time median_s(int repeats, F&& f) {
  std::vector<double> walls, cpus;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    f();
    cpus.push_back(cpu_seconds() - c0);
    walls.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::sort(walls.begin(), walls.end());
  std::sort(cpus.begin(), cpus.end());
  return {walls[walls.size() / 2], cpus[cpus.size() / 2]};
}

struct Scene {
  int side;
  Mesh mesh;
  std::unique_ptr<AsapEnergy> energy;
  RowMatrix E;
  Constraints constraints;
  Eigen::MatrixXd handle_values;
};

/// The scene of bench_pipeline.cpp: a unit square, ASAP, four corner handles pulled apart.
std::unique_ptr<Scene> make_scene(long triangles) {
  auto s = std::make_unique<Scene>();
  s->side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  const int n = s->side;
  s->mesh = planar_grid(n, n, 1.0, 1.0);
  s->energy = std::make_unique<AsapEnergy>(s->mesh);
  s->E = assemble_operator(*s->energy);
  const Index handles[] = {0, n, n * (n + 1), n * (n + 1) + n};
  Eigen::MatrixXd positions(4, 2);
  positions << 0, 0, 1, 0, 0.2, 1.3, 1.4, 0.9;
  s->handle_values.resize(8, 1);
  for (int h = 0; h < 4; ++h)
    for (int c = 0; c < 2; ++c) {
      s->constraints.hard.push_back(2 * handles[h] + c);
      s->handle_values(2 * h + c, 0) = positions(h, c);
    }
  return s;
}

SmoothingNorm make_norm(const Mesh& mesh, double beta) {
  SmoothingNormOptions options;
  options.beta = beta;
  return SmoothingNorm(mesh, options);
}

/// E^T W_n E with D_n E formed: the direct assembly, the baseline the fused one is measured against.
SparseMatrix normal_through_differences(const SmoothingNorm& norm, const RowMatrix& E) {
  const int n = norm.components_of(E.rows());
  Eigen::VectorXd integral(E.rows());
  for (Index r = 0; r < E.rows(); ++r) integral(r) = (1.0 - norm.beta()) * norm.element_weights()(r / n);
  if (norm.beta() == 0.0) return weighted_gram({{E, integral}});
  const RowMatrix DE = facet_differences(norm.facets(), E, n);
  Eigen::VectorXd variation(DE.rows());
  for (Index r = 0; r < DE.rows(); ++r) variation(r) = norm.beta() * norm.facet_weights()(r / n);
  return weighted_gram({{E, integral}, {DE, variation}});
}

void normal_table(const Scene& s, int repeats) {
  for (double beta : {0.0, 0.4}) {
    const SmoothingNorm norm = make_norm(s.mesh, beta);
    SparseMatrix Q;
    const Time through = median_s(repeats, [&] { Q = normal_through_differences(norm, s.E); });
    const Time direct = median_s(repeats, [&] { Q = norm.normal_matrix(s.E); });
    Time refill{NAN, NAN};
#ifdef SQE_HAS_REFILL
    SparseMatrix kept;
    std::unique_ptr<NormalMatrixCache> cache;
    norm.update_normal_matrix(s.E, kept, cache);
    refill = median_s(repeats, [&] { norm.update_normal_matrix(s.E, kept, cache); });
#endif
    std::printf("| %ld | %.1f | %.1fM | %.3f (%.3f) | %.3f (%.3f) | %.3f (%.3f) |\n",
                static_cast<long>(s.mesh.element_count()), beta, Q.nonZeros() / 1e6, through.wall, through.cpu, direct.wall,
                direct.cpu, refill.wall, refill.cpu);
  }
}

const char* ordering_name(int ordering) {
  switch (ordering) {
    case CHOLMOD_AMD: return "amd";
    case CHOLMOD_METIS: return "metis";
    case CHOLMOD_NESDIS: return "nesdis";
    case CHOLMOD_NATURAL: return "natural";
    case CHOLMOD_GIVEN: return "given";
    case CHOLMOD_COLAMD: return "colamd";
    default: return "?";
  }
}

void ordering_table(const Scene& s, int repeats) {
  for (double beta : {0.0, 0.4}) {
    const SmoothingNorm norm = make_norm(s.mesh, beta);
#ifdef SQE_HAS_CANCELLING
    // The block QuadraticProblem factorises: ASAP's cancelling u-v couplings left out.
    const auto cancelling = s.energy->cancelling_couplings();
    const SparseMatrix A = split_free_fixed(norm.normal_matrix(s.E), s.constraints, cancelling.get()).free_free;
#else
    const SparseMatrix A = split_free_fixed(norm.normal_matrix(s.E), s.constraints).free_free;
#endif
    for (const char* ordering : {"default", "amd", "metis", "nesdis"}) {
      double lnz = 0, flops = 0;
      std::string chosen;
      auto configure = [&](cholmod_common& c) {
        c.print = 0;
        if (std::strcmp(ordering, "default") == 0) return;
        c.nmethods = 1;
        c.method[0].ordering = std::strcmp(ordering, "amd") == 0     ? CHOLMOD_AMD
                               : std::strcmp(ordering, "metis") == 0 ? CHOLMOD_METIS
                                                                     : CHOLMOD_NESDIS;
        c.postorder = 1;
      };
      const Time analyse = median_s(repeats, [&] {
        Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt;
        configure(llt.cholmod());
        llt.analyzePattern(A);
        lnz = llt.cholmod().lnz;
        flops = llt.cholmod().fl;
        chosen = ordering_name(llt.cholmod().method[llt.cholmod().selected].ordering);
      });
      Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt;
      configure(llt.cholmod());
      llt.analyzePattern(A);
      const Time factorise = median_s(repeats, [&] { llt.factorize(A); });
      std::printf("| %ld | %.1f | %s (%s) | %.1fM | %.2fM | %.2f | %.1f | %.3f (%.3f) | %.3f (%.3f) | %s |\n",
                  static_cast<long>(s.mesh.element_count()), beta, ordering, chosen.c_str(), A.nonZeros() / 1e6,
                  lnz / 1e6, lnz / A.nonZeros(), flops / 1e9, analyse.wall, analyse.cpu, factorise.wall, factorise.cpu,
                  llt.info() == Eigen::Success ? "ok" : "FAILED");
    }
#ifdef SQE_HAS_REFILL
    // The backend's rule (cholmod:ordering=auto) through the library: times only.
    std::unique_ptr<LinearSolver> solver;
    bool ok = true;
    const Time analyse = median_s(repeats, [&] {
      solver = make_linear_solver(parse_solver_config("cholmod:ordering=auto"));
      ok = solver->analyze(A).success && ok;
    });
    const Time factorise = median_s(repeats, [&] { ok = solver->factorize(A).success && ok; });
    std::printf("| %ld | %.1f | auto (backend) | %.1fM | | | | %.3f (%.3f) | %.3f (%.3f) | %s |\n",
                static_cast<long>(s.mesh.element_count()), beta, A.nonZeros() / 1e6, analyse.wall, analyse.cpu,
                factorise.wall, factorise.cpu, ok ? "ok" : "FAILED");
#endif
  }
}

struct RunTimes {
  double assemble = 0, norm = 0, problem = 0, solve = 0;
  double cpu = 0;  // CPU time of the whole run
  double total() const { return assemble + norm + problem + solve; }
};

/// One whole run, each stage timed once.
/// `all_entries`: keep ASAP's cancelling u-v couplings in the factorised block (what they cost).
RunTimes whole_run(long triangles, double beta, const std::string& solver, bool all_entries) {
  RunTimes t;
  const double c0 = cpu_seconds();
  auto t0 = Clock::now();
  auto lap = [&] {
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - t0).count();
    t0 = now;
    return dt;
  };
  const int side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  const Mesh mesh = planar_grid(side, side, 1.0, 1.0);
  const AsapEnergy energy(mesh);
  const RowMatrix E = assemble_operator(energy);
  t.assemble = lap();
  const SmoothingNorm norm = make_norm(mesh, beta);
  t.norm = lap();
  const Index handles[] = {0, side, side * (side + 1), side * (side + 1) + side};
  Constraints constraints;
  for (Index h : handles)
    for (int c = 0; c < 2; ++c) constraints.hard.push_back(2 * h + c);
  Eigen::MatrixXd values(8, 1);
  values << 0, 0, 1, 0, 0.2, 1.3, 1.4, 0.9;
  lap();
#ifdef SQE_HAS_CANCELLING
  // As EnergyMinimizer builds it: the energy's cancelling couplings left out.
  const QuadraticProblem problem(E, norm, constraints, make_linear_solver(parse_solver_config(solver)),
                                 all_entries ? nullptr : energy.cancelling_couplings());
#else
  (void)all_entries;
  const QuadraticProblem problem(E, norm, constraints, parse_solver_config(solver));
#endif
  t.problem = lap();
  const SolveResult result = problem.solve(Eigen::MatrixXd::Zero(E.rows(), 1), values);
  t.solve = lap();
  t.cpu = cpu_seconds() - c0;
  if (!result.status.success) std::printf("solve failed: %s\n", result.status.message.c_str());
  return t;
}

void whole_run_table(long triangles, int repeats, const std::vector<std::string>& variants) {
  for (const std::string& variant : variants) {
    // "NAME+all": the solver NAME with every entry kept.
    const bool all_entries = variant.size() > 4 && variant.compare(variant.size() - 4, 4, "+all") == 0;
    const std::string solver = all_entries ? variant.substr(0, variant.size() - 4) : variant;
    RunTimes runs[2];
    for (int b = 0; b < 2; ++b) {
      std::vector<RunTimes> all;
      for (int r = 0; r < repeats; ++r) all.push_back(whole_run(triangles, b == 0 ? 0.0 : 0.4, solver, all_entries));
      std::sort(all.begin(), all.end(), [](const RunTimes& x, const RunTimes& y) { return x.total() < y.total(); });
      runs[b] = all[all.size() / 2];
      std::printf("| %ld | %s | %.1f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", triangles, variant.c_str(),
                  b == 0 ? 0.0 : 0.4, runs[b].assemble, runs[b].norm, runs[b].problem, runs[b].solve, runs[b].total(),
                  runs[b].cpu);
    }
    std::printf("| %ld | %s | ratio | | | %.2f | | %.2f | %.2f |\n", triangles, variant.c_str(),
                runs[1].problem / runs[0].problem, runs[1].total() / runs[0].total(), runs[1].cpu / runs[0].cpu);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured, also in a file
  int repeats = 3, threads = 0;
  std::string tables = "123";
  std::vector<long> sizes;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--repeats") == 0 && a + 1 < argc)
      repeats = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--threads") == 0 && a + 1 < argc)
      threads = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--tables") == 0 && a + 1 < argc)
      tables = argv[++a];
    else
      sizes.push_back(std::atol(argv[a]));
  }
  if (sizes.empty()) sizes.push_back(250000);
  const sqe::ThreadLimit limit(threads);
  std::printf("threads: %d (of %d)\n\n", threads == 0 ? sqe::hardware_thread_count() : threads,
              sqe::hardware_thread_count());
  if (tables.find('1') != std::string::npos) {
    std::printf("| triangles | beta | nnz(Q) | through D_n E, s (CPU) | direct, s (CPU) | refill, s (CPU) |\n|---:|---:|---:|---:|---:|---:|\n");
    for (long size : sizes) normal_table(*make_scene(size), repeats);
    std::printf("\n");
  }
  if (tables.find('2') != std::string::npos) {
    std::printf("| triangles | beta | ordering (used) | nnz(A) | nnz(L) | nnz(L)/nnz(A) | Gflop | analyse, s (CPU) | factorise, s (CPU) | |\n"
                "|---:|---:|---|---:|---:|---:|---:|---:|---:|---|\n");
    for (long size : sizes) ordering_table(*make_scene(size), repeats);
    std::printf("\n");
  }
  if (tables.find('3') != std::string::npos) {
    std::printf("| triangles | solver | beta | assemble E (s) | W_n (s) | problem (s) | solve (s) | total (s) | CPU (s) |\n"
                "|---:|---|---:|---:|---:|---:|---:|---:|---:|\n");
#ifdef SQE_HAS_REFILL
    // "+all": ASAP's cancelling couplings kept (what leaving them out saves).
    const std::vector<std::string> solvers = {"cholmod", "cholmod+all", "cholmod:split=never",
                                              "cholmod:split=never+all", "cholmod:ordering=nesdis"};
#else
    const std::vector<std::string> solvers = {"cholmod"};
#endif
    for (long size : sizes) whole_run_table(size, repeats, solvers);
  }
  return 0;
}
