// Continuous deformation (AKAP, sec. 5.4) of tet boxes of about 10k and 100k tets: the bottom face
// fixed, the top face twisted 45 degrees about the box's axis. Per step: wall time, symbolic
// analyses and numeric factorisations (cumulative); and one velocity system set up from scratch
// (analysis + factorisation) against EnergyMinimizer::refactorize (factorisation only); then the
// parts of one stage: assembly of E, E^T W_n E, symbolic analysis, numeric factorisation.
// `sqe_bench_flow [solver] [steps] [n...]` (default cholmod, 3 (0: no flows), boxes n x n x (n-1) for n = 12
// and 26: 9504 and 101400 tets); docs/volumes.md has the tables.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// Bottom face fixed (a rigid group that does not move), top face twisted about the vertical axis.
sqe::HandlePaths twist(const sqe::Mesh& box, double height) {
  sqe::RigidPath bottom, top;
  for (sqe::Index v = 0; v < box.vertex_count(); ++v) {
    if (box.vertices(v, 2) < 1e-12) bottom.vertices.push_back(v);
    if (box.vertices(v, 2) > height - 1e-12) top.vertices.push_back(v);
  }
  for (sqe::RigidPath* group : {&bottom, &top}) {
    group->rest.resize(static_cast<sqe::Index>(group->vertices.size()), 3);
    for (size_t i = 0; i < group->vertices.size(); ++i) group->rest.row(static_cast<sqe::Index>(i)) = box.vertices.row(group->vertices[i]);
    group->center = Eigen::Vector3d(0.5, 0.5, 0.5);
    group->translation = Eigen::Vector3d::Zero();
  }
  top.angle = 3.14159265358979323846 / 4;
  sqe::HandlePaths paths;
  paths.dimension = 3;
  paths.rigid = {bottom, top};
  return paths;
}

}  // namespace

int main(int argc, char** argv) {
  sqe::SolverOptions solver;
  solver.name = argc > 1 ? argv[1] : "cholmod";
  const int steps = argc > 2 ? std::atoi(argv[2]) : 3;
  std::vector<int> sizes;
  for (int i = 3; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {12, 26};
  std::vector<std::string> parts;
  std::printf("| tets | vertices | integrator | steps | s/step | analyses | factorisations | set-up from scratch (s) | refactorize (s) | flips | isometric max |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const int n : sizes) {
    const sqe::Mesh box = sqe::tet_box(n, n, n - 1, 1.0, 1.0, 1.0);
    const sqe::HandlePaths paths = twist(box, 1.0);
    // One velocity system from scratch vs refactorised for the next shape.
    const std::vector<sqe::Index> handles = paths.handle_vertices();
    sqe::SmoothingNormOptions norm_options;
    norm_options.beta = 0.3;
    const sqe::SmoothingNorm norm(box, norm_options);
    const sqe::TetAkapEnergy first(box);
    auto t = Clock::now();
    sqe::EnergyMinimizer minimizer(first, norm, sqe::VertexConstraints::hard(handles), solver);
    const double scratch = seconds_since(t);
    Eigen::MatrixXd x = box.vertices;
    x.col(0) += 0.01 * box.vertices.col(2);
    const sqe::TetAkapEnergy next(box, x);
    t = Clock::now();
    minimizer.refactorize(next);
    const double refactorize = seconds_since(t);
    {  // the parts of one stage
      t = Clock::now();
      const sqe::RowMatrix E = sqe::assemble_operator(next);
      const double assembly = seconds_since(t);
      t = Clock::now();
      const sqe::SparseMatrix normal = norm.normal_matrix(E);
      const double gram = seconds_since(t);
      sqe::Constraints constraints;
      for (const sqe::Index v : handles)
        for (int c = 0; c < 3; ++c) constraints.hard.push_back(3 * v + c);
      const sqe::SparseMatrix free_free = sqe::split_free_fixed(normal, constraints).free_free;
      auto linear = sqe::make_linear_solver(solver);
      t = Clock::now();
      linear->analyze(free_free);
      const double analyze = seconds_since(t);
      t = Clock::now();
      linear->factorize(free_free);
      const double factorize = seconds_since(t);
      char line[256];
      std::snprintf(line, sizeof line, "| %ld | %ld | %.3f | %.3f | %.3f | %.3f |", static_cast<long>(box.element_count()),
                    static_cast<long>(free_free.rows()), assembly, gram, analyze, factorize);
      parts.push_back(line);
    }
    for (const auto integrator : {sqe::FlowIntegrator::euler, sqe::FlowIntegrator::rk4}) {
      if (steps < 1) break;  // steps 0: the parts of one stage only
      sqe::FlowOptions options;
      options.norm.beta = 0.3;
      options.solver = solver;
      options.steps = steps;
      options.integrator = integrator;
      const sqe::FlowResult r = sqe::continuous_deformation(box, paths, options);
      double per_step = 0;
      for (const auto& s : r.steps) per_step += s.seconds;
      per_step /= static_cast<double>(r.steps.size());
      std::printf("| %ld | %ld | %s | %d | %.3f | %d | %d | %.3f | %.3f | %zu | %.4f |\n",
                  static_cast<long>(box.element_count()), static_cast<long>(box.vertex_count()),
                  sqe::to_string(integrator).c_str(), steps, per_step, r.analyses, r.factorizations, scratch,
                  refactorize, r.quality.flipped.size(), r.quality.isometric_summary.max);
      std::fflush(stdout);
    }
  }
  std::printf("\n| tets | free unknowns | assembly of E (s) | E^T W_n E (s) | analyze (s) | factorize (s) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const auto& line : parts) std::printf("%s\n", line.c_str());
  return 0;
}
