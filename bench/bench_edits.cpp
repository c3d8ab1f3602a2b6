// Editing the handles of a planar ASAP deformation without refactorising: the time of an edit
// (add 1, 10, 100 handle vertices; remove 1, 10) plus one solve with EditableQuadraticProblem,
// against what a caller did before, a new QuadraticProblem for the edited handles (E^T N E,
// elimination, analysis, factorisation) plus one solve. planar_grid meshes of about 100k and 1M
// triangles, the left and right columns of vertices hard, beta 0 and 0.3, cholmod.
// `sqe_bench_edits [--small]` (--small: the 100k mesh only) prints a table in milliseconds and
// the largest relative difference between the two solutions.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;
using sqe::Index;

double ms_since(Clock::time_point t0) { return 1e3 * std::chrono::duration<double>(Clock::now() - t0).count(); }

std::vector<Index> unknowns_of(const std::vector<Index>& vertices) {
  std::vector<Index> u;
  for (Index v : vertices) u.insert(u.end(), {2 * v, 2 * v + 1});
  return u;
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

void run(int n, double beta) {
  const sqe::Mesh mesh = sqe::planar_grid(n, n, 1.0 * n, 1.0 * n);
  const sqe::AsapEnergy asap(mesh);
  sqe::SmoothingNormOptions norm_options;
  norm_options.beta = beta;
  const sqe::SmoothingNorm norm(mesh, norm_options);
  const sqe::RowMatrix E = sqe::assemble_operator(asap);
  const sqe::SolverOptions solver = sqe::parse_solver_config("cholmod");
  auto vertex = [&](Index i, Index j) { return j * (n + 1) + i; };
  // Hard: the left and right columns; the last 10 of the right column are the ones removed.
  std::vector<Index> handles;
  for (Index j = 0; j <= n; ++j) handles.push_back(vertex(0, j));
  for (Index j = 0; j <= n; ++j) handles.push_back(vertex(n, j));
  // 100 interior vertices spread over the grid, the candidates to add.
  std::vector<Index> interior;
  std::set<Index> seen;
  for (Index k = 0; interior.size() < 100; ++k) {
    const Index v = vertex(1 + (k * 37 + 11) % (n - 1), 1 + (k * 61 + 5) % (n - 1));
    if (seen.insert(v).second) interior.push_back(v);
  }

  const auto t_build = Clock::now();
  sqe::EditOptions options;
  options.max_extra_unknowns = 1 << 30;  // always edit: the bench measures the crossover
  sqe::EditableQuadraticProblem problem(E, norm, {unknowns_of(handles), {}, {}}, solver, options);
  const double build = ms_since(t_build);
  std::srand(3);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Random(E.rows(), 1);
  auto values_for = [&](const std::vector<Index>& hard) {
    Eigen::MatrixXd v(static_cast<Index>(hard.size()), 1);
    for (size_t k = 0; k < hard.size(); ++k) {
      const Index vtx = hard[k] / 2, coord = hard[k] % 2;
      v(static_cast<Index>(k), 0) = mesh.vertices(vtx, coord) * (coord == 0 && vtx % (n + 1) == n ? 1.2 : 1.0);
    }
    return v;
  };
  const auto t_plain = Clock::now();
  (void)problem.solve(c, values_for(problem.hard()));
  const double plain_solve = ms_since(t_plain);

  struct Case {
    const char* name;
    std::vector<Index> vertices;
    bool add;
  };
  std::vector<Case> cases = {{"add 1", {interior.begin(), interior.begin() + 1}, true},
                             {"add 10", {interior.begin(), interior.begin() + 10}, true},
                             {"add 100", interior, true},
                             {"remove 1", {handles.end() - 1, handles.end()}, false},
                             {"remove 10", {handles.end() - 10, handles.end()}, false}};
  for (const Case& edit : cases) {
    const std::vector<Index> unknowns = unknowns_of(edit.vertices);
    const auto t0 = Clock::now();
    if (edit.add)
      problem.add_hard(unknowns);
    else
      problem.remove_hard(unknowns);
    const double edit_ms = ms_since(t0);
    const Eigen::MatrixXd values = values_for(problem.hard());
    const auto t1 = Clock::now();
    const sqe::SolveResult edited = problem.solve(c, values);
    const double solve_ms = ms_since(t1);

    const auto t2 = Clock::now();
    const sqe::QuadraticProblem fresh(E, norm, problem.constraints(), solver);
    const double fresh_build = ms_since(t2);
    const auto t3 = Clock::now();
    const sqe::SolveResult expected = fresh.solve(c, values);
    const double fresh_solve = ms_since(t3);
    const double difference = edited.status.success && expected.status.success
                                  ? relative_difference(edited.solution, expected.solution)
                                  : -1.0;
    std::printf("%9d %4.1f %-10s %4ld %4s %10.1f %10.1f %10.1f %12.1f %10.1f %8.2f %9.1e %3d\n",
                static_cast<int>(mesh.element_count()), beta, edit.name, static_cast<long>(problem.extra_unknowns()),
                problem.keeps_solved_columns() ? "Z" : "2bs", edit_ms, solve_ms, edit_ms + solve_ms, fresh_build,
                fresh_solve, (fresh_build + fresh_solve) / (edit_ms + solve_ms), difference,
                problem.factorization_count());
    std::fflush(stdout);
    // Back to the construction's handles: undoing an edit costs no back-substitution.
    if (edit.add)
      problem.remove_hard(unknowns);
    else
      problem.add_hard(unknowns);
  }
  std::printf("%9d %4.1f (build: %.1f ms, plain solve: %.1f ms, %ld unknowns)\n",
              static_cast<int>(mesh.element_count()), beta, build, plain_solve, static_cast<long>(problem.unknowns()));
}

}  // namespace

int main(int argc, char** argv) {
  const bool small = argc > 1 && std::strcmp(argv[1], "--small") == 0;
  std::printf("%9s %4s %-10s %4s %4s %10s %10s %10s %12s %10s %8s %9s %3s\n", "triangles", "beta", "edit", "p",
              "mode", "edit (ms)", "solve", "edit+solve", "new problem", "its solve", "speedup", "rel diff",
              "fac");
  std::vector<int> sizes = {224};  // 100,352 triangles
  if (!small) sizes.push_back(707);  // 999,698 triangles
  for (int n : sizes)
    for (double beta : {0.0, 0.3}) run(n, beta);
  return 0;
}
