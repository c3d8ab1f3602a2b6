// LSCM end to end at beta 0 (the parametrisation of sec. 5.5 without I/O): assembly of E,
// E^T A_n E, elimination of the two pins, CHOLMOD analyse and factorise, one solve. Two ways,
// interleaved in one run: the u-v couplings that cancel analytically (LscmEnergy::
// cancelling_couplings) left out of the factorised block, as EnergyMinimizer does, and every
// assembled entry kept (the round-off included), as before. Meshes: generated paraboloid caps
// of about 160k and 640k triangles, or the files given, each subdivided `levels` times (1-to-4).
//   sqe_bench_lscm [rounds] [levels] [MESH ...]
// prints medians in seconds and the largest distance between the two maps (relative to the
// map's size).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench_disks.h"
#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// Times the analysis and the factorisation of the solver it wraps.
class TimedSolver final : public sqe::LinearSolver {
 public:
  explicit TimedSolver(std::unique_ptr<sqe::LinearSolver> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  double analyse_seconds = 0, factorise_seconds = 0;
  long factorised_nonzeros = 0;

 private:
  sqe::SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    const auto start = Clock::now();
    sqe::SolverStatus status = inner_->analyze(matrix);
    analyse_seconds += since(start);
    factorised_nonzeros = static_cast<long>(matrix.nonZeros());
    return status;
  }
  sqe::SolverStatus do_factorize(const Eigen::SparseMatrix<double>& matrix) override {
    const auto start = Clock::now();
    sqe::SolverStatus status = inner_->factorize(matrix);
    factorise_seconds += since(start);
    return status;
  }
  sqe::SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    return inner_->solve(rhs, solution);
  }
  std::unique_ptr<sqe::LinearSolver> inner_;
};

struct Run {
  double assembly = 0, normal = 0, analyse = 0, factorise = 0, solve = 0, total = 0;
  long nonzeros = 0;
  Eigen::MatrixXd uv;
};

/// One LSCM solve; the normal-matrix time is the rest of the problem's set-up (E^T A_n E and
/// the elimination).
Run lscm(const sqe::Mesh& surface, bool leave_out) {
  Run run;
  const auto start = Clock::now();
  const sqe::LscmEnergy energy(surface);
  const sqe::HandleSet pins = sqe::default_pins(surface);
  auto t = Clock::now();
  const sqe::RowMatrix E = sqe::assemble_operator(energy);
  const sqe::SmoothingNorm norm(surface);
  run.assembly = since(t);
  sqe::Constraints constraints;
  Eigen::MatrixXd hard(4, 1);
  for (int p = 0; p < 2; ++p)
    for (int c = 0; c < 2; ++c) {
      constraints.hard.push_back(2 * pins.vertices[p] + c);
      hard(2 * p + c) = pins.positions(p, c);
    }
  auto solver = std::make_unique<TimedSolver>(sqe::make_linear_solver(sqe::SolverOptions{}));
  TimedSolver& timed = *solver;
  t = Clock::now();
  const sqe::QuadraticProblem problem(E, norm, constraints, std::move(solver),
                                      leave_out ? energy.cancelling_couplings() : nullptr);
  const double setup = since(t);
  if (!problem.factorization_status().success) {
    std::fprintf(stderr, "factorisation failed: %s\n", problem.factorization_status().message.c_str());
    std::exit(1);
  }
  run.analyse = timed.analyse_seconds;
  run.factorise = timed.factorise_seconds;
  run.normal = setup - run.analyse - run.factorise;
  run.nonzeros = timed.factorised_nonzeros;
  t = Clock::now();
  const sqe::SolveResult result = problem.solve(Eigen::MatrixXd::Zero(E.rows(), 1), hard);
  run.solve = since(t);
  run.total = since(start);
  run.uv = result.solution.reshaped(2, surface.vertex_count()).transpose();
  return run;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void measure(const std::string& name, const sqe::Mesh& surface, int rounds) {
  std::vector<Run> kept, left_out;
  for (int r = 0; r < rounds; ++r) {  // interleaved, the order swapped every round
    if (r % 2 == 0) {
      kept.push_back(lscm(surface, false));
      left_out.push_back(lscm(surface, true));
    } else {
      left_out.push_back(lscm(surface, true));
      kept.push_back(lscm(surface, false));
    }
  }
  const Eigen::MatrixXd& a = kept.front().uv;
  const Eigen::MatrixXd& b = left_out.front().uv;
  const double size = (a.colwise().maxCoeff() - a.colwise().minCoeff()).norm();
  const double apart = (a - b).rowwise().norm().maxCoeff() / size;
  auto row = [&](const char* how, const std::vector<Run>& runs) {
    auto med = [&](double Run::*field) {
      std::vector<double> v;
      for (const Run& run : runs) v.push_back(run.*field);
      return median(v);
    };
    std::printf("| %s | %d | %s | %ld | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", name.c_str(),
                static_cast<int>(surface.element_count()), how, runs.front().nonzeros, med(&Run::assembly),
                med(&Run::normal), med(&Run::analyse), med(&Run::factorise), med(&Run::solve), med(&Run::total));
  };
  row("all entries kept", kept);
  row("cancelling left out", left_out);
  std::vector<double> ratios;
  for (int r = 0; r < rounds; ++r) ratios.push_back(left_out[r].total / kept[r].total);
  std::printf("|   | | left out / kept (median of rounds) %.2f, maps apart %.1e of their size | | | | | | | |\n",
              median(ratios), apart);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const int levels = argc > 2 ? std::max(0, std::atoi(argv[2])) : 0;
  std::printf("| mesh | triangles | factorised block | nnz | E, W_n (s) | E^T A_n E, elimination | analyse | "
              "factorise | solve | total |\n|---|---:|---|---:|---:|---:|---:|---:|---:|---:|\n");
  sqe::bench::for_each_disk(argc, argv, 3, levels,
                            [&](const std::string& name, const sqe::Mesh& mesh) { measure(name, mesh, rounds); });
  return 0;
}
