// Set-up and right-hand side of the constrained quadratic problem at about 160k triangles (a
// paraboloid cap, curved_patch(283, 0.3)), without the factorisation: E^T N E alone, the whole
// QuadraticProblem set-up with a solver that does nothing (so set-up minus E^T N E is the handle
// elimination and whatever else the set-up precomputes), and one solve with that solver (the
// right-hand side: E^T N c restricted to the free unknowns, minus the hard-constraint terms).
// LSCM (coupled, two pins) and ARAP parametrisation (per coordinate, one pin), beta 0 and 0.2.
// `sqe_bench_setup [repeats]` prints medians in milliseconds. Uses only calls that builds without a
// precomputed right-hand side have too, so that one source times two builds side by side.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;

/// A solver that factorises nothing and returns the right-hand side as the solution.
class NullSolver final : public sqe::LinearSolver {
 public:
  std::string name() const override { return "null"; }

 private:
  sqe::SolverStatus do_analyze(const Eigen::SparseMatrix<double>&) override { return ok(); }
  sqe::SolverStatus do_factorize(const Eigen::SparseMatrix<double>&) override { return ok(); }
  sqe::SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    solution = rhs;
    return ok();
  }
  static sqe::SolverStatus ok() {
    sqe::SolverStatus status;
    status.success = true;
    return status;
  }
};

template <class F>
double median_ms(int repeats, F&& f) {
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    times.push_back(1e3 * std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

void run(const char* name, const sqe::Energy& energy, double beta, int repeats) {
  const sqe::RowMatrix E = sqe::assemble_operator(energy);
  sqe::SmoothingNormOptions options;
  options.beta = beta;
  const sqe::SmoothingNorm norm(energy.mesh(), options);
  const int d = energy.coordinates();
  const sqe::Index pins[] = {0, energy.mesh().vertex_count() - 1};
  sqe::Constraints constraints;
  sqe::Index m = d;
  if (energy.form() == sqe::EnergyForm::coupled) {
    m = 1;
    for (sqe::Index v : pins)
      for (int k = 0; k < d; ++k) constraints.hard.push_back(d * v + k);
  } else {
    constraints.hard.push_back(pins[0]);
  }
  std::srand(1);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Random(E.rows(), m);
  const Eigen::MatrixXd hard = Eigen::MatrixXd::Random(static_cast<sqe::Index>(constraints.hard.size()), m);
  sqe::SparseMatrix Q;
  const double normal = median_ms(repeats, [&] { Q = norm.normal_matrix(E); });
  const double setup =
      median_ms(repeats, [&] { const sqe::QuadraticProblem p(E, norm, constraints, std::make_unique<NullSolver>()); });
  const sqe::QuadraticProblem problem(E, norm, constraints, std::make_unique<NullSolver>());
  double check = 0.0;
  const double rhs = median_ms(3 * repeats, [&] { check += problem.solve(c, hard).solution.sum(); });
  std::printf("%-22s %4.1f %9d %10ld %10.2f %10.2f %10.2f %10.2f   (%.6e)\n", name, beta,
              static_cast<int>(energy.mesh().element_count()), static_cast<long>(Q.nonZeros()), normal, setup,
              setup - normal, rhs, check / (3 * repeats));
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
  std::printf("%-22s %4s %9s %10s %10s %10s %10s %10s\n", "case", "beta", "triangles", "nnz(Q)", "EtNE (ms)",
              "set-up", "set-up-EtNE", "rhs (ms)");
  const sqe::Mesh cap = sqe::curved_patch(283, 0.3);
  const sqe::LscmEnergy lscm(cap);
  const sqe::ArapParametrizationEnergy param(cap);
  for (double beta : {0.0, 0.2}) {
    run("lscm", lscm, beta, repeats);
    run("arap parametrization", param, beta, repeats);
  }
  return 0;
}
