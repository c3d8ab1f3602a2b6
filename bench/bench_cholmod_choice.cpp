// The cholmod backend's fixed choices (split, ordering) against split=auto, in process, on the
// free block of LSCM (beta 0, the cancelling u-v couplings left out, as EnergyMinimizer
// factorises it; default pins) of the meshes given, each subdivided `levels` times, or of the
// generated caps of about 160k and 640k triangles. For every matrix: AMD's factorisation flops
// per unknown (CHOLMOD's analysis, the quantity split=auto decides by), then `rounds`
// interleaved rounds (the order of the choices reversed every other round) of analyse +
// factorise through make_linear_solver("cholmod:..."), wall and process CPU seconds. The table
// gives medians, and per choice the median over the rounds of its wall time / the best fixed
// choice's in that round.
//   sqe_bench_cholmod_choice [rounds] [threads] [levels] [MESH ...]
#include <Eigen/CholmodSupport>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "bench_disks.h"
#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Keeps the matrix it is asked to analyse (the free block) and factorises nothing else.
class CapturingSolver final : public sqe::LinearSolver {
 public:
  explicit CapturingSolver(Eigen::SparseMatrix<double>* into) : into_(into) {}
  std::string name() const override { return "capture"; }

 private:
  sqe::SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    *into_ = matrix;
    return {};
  }
  sqe::SolverStatus do_factorize(const Eigen::SparseMatrix<double>&) override { return {}; }
  sqe::SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    solution = rhs;
    return {};
  }
  Eigen::SparseMatrix<double>* into_;
};

/// LSCM's free block at beta 0 with the default pins, as EnergyMinimizer factorises it.
Eigen::SparseMatrix<double> lscm_block(const sqe::Mesh& surface) {
  const sqe::LscmEnergy energy(surface);
  const sqe::HandleSet pins = sqe::default_pins(surface);
  const sqe::RowMatrix E = sqe::assemble_operator(energy);
  const sqe::SmoothingNorm norm(surface);
  sqe::Constraints constraints;
  for (int p = 0; p < 2; ++p)
    for (int c = 0; c < 2; ++c) constraints.hard.push_back(2 * pins.vertices[p] + c);
  Eigen::SparseMatrix<double> block;
  const sqe::QuadraticProblem problem(E, norm, constraints, std::make_unique<CapturingSolver>(&block),
                                      energy.cancelling_couplings());
  return block;
}

/// AMD's supernodal factorisation flops per unknown (what cholmod:ordering=auto and split=auto read).
double amd_flops_per_unknown(const Eigen::SparseMatrix<double>& A) {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
  llt.cholmod().nmethods = 1;
  llt.cholmod().method[0].ordering = CHOLMOD_AMD;
  llt.cholmod().postorder = 1;
  llt.analyzePattern(A);
  return llt.cholmod().fl / static_cast<double>(A.rows());
}

const std::vector<std::string> kChoices = {"cholmod", "cholmod:split=never,ordering=amd", "cholmod:split=never,ordering=nesdis",
                                           "cholmod:split=always"};

void measure(const std::string& name, const sqe::Mesh& surface, int rounds) {
  const Eigen::SparseMatrix<double> A = lscm_block(surface);
  const double flops = amd_flops_per_unknown(A);
  std::vector<std::vector<double>> wall(kChoices.size()), cpu(kChoices.size());
  for (int r = 0; r < rounds; ++r)
    for (size_t i = 0; i < kChoices.size(); ++i) {
      const size_t c = r % 2 == 0 ? i : kChoices.size() - 1 - i;
      auto solver = sqe::make_linear_solver(sqe::parse_solver_config(kChoices[c]));
      const double cpu_start = cpu_seconds();
      const auto start = Clock::now();
      const sqe::SolverStatus analysed = solver->analyze(A);
      const sqe::SolverStatus status = analysed.success ? solver->factorize(A) : analysed;
      wall[c].push_back(since(start));
      cpu[c].push_back(cpu_seconds() - cpu_start);
      if (!status.success)
        std::fprintf(stderr, "%s: %s failed: %s\n", name.c_str(), kChoices[c].c_str(), status.message.c_str());
    }
  for (size_t c = 0; c < kChoices.size(); ++c) {
    std::vector<double> ratio;
    for (int r = 0; r < rounds; ++r) {
      double best = 1e300;
      for (size_t f = 1; f < kChoices.size(); ++f) best = std::min(best, wall[f][r]);
      ratio.push_back(wall[c][r] / best);
    }
    std::printf("| %s | %ld | %.0f | %s | %.3f | %.3f | %.2f |\n", name.c_str(), static_cast<long>(A.rows()), flops,
                c == 0 ? "auto" : kChoices[c].c_str() + 8, median(wall[c]), median(cpu[c]), median(ratio));
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const sqe::ThreadLimit threads(argc > 2 ? std::atoi(argv[2]) : 0);
  const int levels = argc > 3 ? std::max(0, std::atoi(argv[3])) : 0;
  std::printf("threads %d\n| mesh | unknowns | AMD flops / unknown | cholmod choice | analyse + factorise, wall (s) | CPU (s) | "
              "wall / best fixed |\n|---|---:|---:|---|---:|---:|---:|\n",
              sqe::active_thread_count());
  sqe::bench::for_each_disk(argc, argv, 4, levels,
                            [&](const std::string& name, const sqe::Mesh& mesh) { measure(name, mesh, rounds); });
  return 0;
}
