// One row of the PETSc table of docs/scaling.md: planar ASAP on a generated grid (about 250k
// triangles by default), beta as given, four corners pinned, one solve with the solver config
// given, on every process of mpirun (or on one without it):
//   mpirun -np P sqe_bench_petsc SOLVER BETA [TRIANGLES]
// prints (rank 0) P, the set-up of the problem (assembly of E, E^T W_n E, handle elimination),
// the analysis, the factorisation (MUMPS) or preconditioner set-up (AMG), the solve, the Krylov
// iterations, the relative difference of the solution from a CHOLMOD solve in the same process
// when asked (--check, one process), and the peak resident memory of each rank. Each row is its
// own process so that the peaks are each row's (bench/petsc_table.sh runs the table).
#include <mpi.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// A solver that times the calls of another and keeps the Krylov iterations of its solves.
class TimedSolver final : public sqe::LinearSolver {
 public:
  explicit TimedSolver(std::unique_ptr<sqe::LinearSolver> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  double analyze_seconds = 0, factorize_seconds = 0;
  mutable double solve_seconds = 0;
  mutable int iterations = 0;

 private:
  sqe::SolverStatus do_analyze(const Eigen::SparseMatrix<double>& A) override {
    const auto t = Clock::now();
    sqe::SolverStatus s = inner_->analyze(A);
    analyze_seconds += since(t);
    return s;
  }
  sqe::SolverStatus do_factorize(const Eigen::SparseMatrix<double>& A) override {
    const auto t = Clock::now();
    sqe::SolverStatus s = inner_->factorize(A);
    factorize_seconds += since(t);
    return s;
  }
  sqe::SolverStatus do_solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const override {
    const auto t = Clock::now();
    sqe::SolverStatus s = inner_->solve(b, x);
    solve_seconds += since(t);
    iterations = std::max(iterations, s.iterations);
    return s;
  }
  std::unique_ptr<sqe::LinearSolver> inner_;
};

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: [mpirun -np P] sqe_bench_petsc SOLVER BETA [TRIANGLES] [--check]\n");
    return 2;
  }
  const std::string config = argv[1];
  const double beta = std::atof(argv[2]);
  const long triangles = argc > 3 ? std::atol(argv[3]) : 250000;
  const bool check = argc > 4 && std::string(argv[4]) == "--check";
  const int n = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));

  const auto t0 = Clock::now();
  const sqe::Mesh grid = sqe::planar_grid(n, n, 1.0, 1.0);
  const sqe::AsapEnergy energy(grid);
  const sqe::RowMatrix E = sqe::assemble_operator(energy);
  sqe::SmoothingNormOptions norm_options;
  norm_options.beta = beta;
  const sqe::SmoothingNorm norm(grid, norm_options);
  // The four corners pinned (coupled unknowns x0 y0 x1 y1 ...), the right ones moved.
  const sqe::Index corners[] = {0, n, (n + 1) * n, (n + 1) * (n + 1) - 1};
  sqe::Constraints constraints;
  for (sqe::Index v : corners)
    for (int k = 0; k < 2; ++k) constraints.hard.push_back(2 * v + k);
  Eigen::MatrixXd hard(8, 1);
  hard << 0, 0, 1.3, 0.4, 0, 1, 1.2, 1.5;
  auto timed = std::make_unique<TimedSolver>(sqe::make_linear_solver(sqe::parse_solver_config(config)));
  TimedSolver& solver = *timed;
  const sqe::QuadraticProblem problem(E, norm, constraints, std::move(timed));
  const double setup = since(t0) - solver.analyze_seconds - solver.factorize_seconds;
  if (!problem.factorization_status().success) {
    std::fprintf(stderr, "%s\n", problem.factorization_status().message.c_str());
    return 1;
  }
  const Eigen::MatrixXd c = sqe::assemble_target(energy);
  const sqe::SolveResult solved = problem.solve(c, hard);
  if (!solved.status.success) {
    std::fprintf(stderr, "%s\n", solved.status.message.c_str());
    return 1;
  }
  const double rss = peak_rss_mb();  // before the reference's factorisation
  double difference = std::nan("");
  if (check) {
    const sqe::QuadraticProblem reference(E, norm, constraints, sqe::parse_solver_config("cholmod"));
    const Eigen::MatrixXd x = reference.solve(c, hard).solution;
    difference = (solved.solution - x).cwiseAbs().maxCoeff() / x.cwiseAbs().maxCoeff();
  }

  int initialized = 0, rank = 0, size = 1;
  MPI_Initialized(&initialized);
  std::vector<double> peaks(1, rss);
  if (initialized) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    peaks.resize(size);
    MPI_Gather(&rss, 1, MPI_DOUBLE, peaks.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  }
  if (rank == 0) {
    std::string peak_text;
    for (double p : peaks) peak_text += (peak_text.empty() ? "" : "/") + std::to_string(static_cast<long>(p));
    std::printf("| %-34s | %d | %.1f | %ld | %ld | %.2f | %.2f | %.2f | %.2f | %d | %.1e | %s |\n", config.c_str(), size,
                beta, static_cast<long>(grid.element_count()), static_cast<long>(solver.size()), setup,
                solver.analyze_seconds, solver.factorize_seconds, solver.solve_seconds, solver.iterations, difference,
                peak_text.c_str());
  }
  return 0;
}
