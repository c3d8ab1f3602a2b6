// Uses sqe::core and sqe::backends only: a user energy (the Dirichlet energy, the gradient per
// triangle), W_n for beta = 0.3 and hard boundary values of a linear function. The minimiser
// of any W_n-weighted gradient fit reproduces a linear function exactly, so the program checks
// the interior against it and exits non-zero on a mismatch.
#include <cmath>
#include <cstdio>

#include <sqe/backends.h>
#include <sqe/core.h>

namespace {

class Dirichlet final : public sqe::Energy {
 public:
  explicit Dirichlet(sqe::Mesh mesh) : mesh_(std::move(mesh)) {}
  const sqe::Mesh& mesh() const override { return mesh_; }
  int components() const override { return 2; }
  int coordinates() const override { return 1; }
  sqe::EnergyForm form() const override { return sqe::EnergyForm::per_coordinate; }
  void local_operator(sqe::Index t, sqe::LocalMatrix& op) const override { op = sqe::element_gradient(mesh_, t); }
  void local_target(sqe::Index, const Eigen::MatrixXd&, sqe::LocalMatrix& target) const override {
    target.setZero(2, 1);
  }

 private:
  sqe::Mesh mesh_;
};

double linear(const Eigen::Vector2d& p) { return 0.5 + p.x() - 2.0 * p.y(); }

}  // namespace

int main() {
  const sqe::Mesh mesh = sqe::planar_grid(12, 9, 1.0, 0.75);
  std::vector<sqe::Index> boundary;
  for (const auto& loop : sqe::boundary_loops(mesh)) boundary.insert(boundary.end(), loop.begin(), loop.end());
  Eigen::MatrixXd values(boundary.size(), 1);
  for (size_t i = 0; i < boundary.size(); ++i) values(i, 0) = linear(mesh.vertices.row(boundary[i]).transpose());

  const Dirichlet energy(mesh);
  const sqe::SmoothingNorm norm(mesh, {/*beta=*/0.3});
  for (const std::string& solver : sqe::linear_solver_names()) {
    sqe::VertexConstraints constraints;
    constraints.hard_vertices = boundary;
    const sqe::EnergyMinimizer minimizer(energy, norm, constraints, sqe::parse_solver_config(solver));
    const sqe::MinimizerResult r = minimizer.solve(values);
    if (!r.status.success) {
      std::fprintf(stderr, "%s: %s\n", solver.c_str(), r.status.message.c_str());
      return 1;
    }
    double error = 0;
    for (sqe::Index v = 0; v < mesh.vertex_count(); ++v)
      error = std::max(error, std::abs(r.positions(v, 0) - linear(mesh.vertices.row(v).transpose())));
    std::printf("%-8s max |u - linear| = %.3g\n", solver.c_str(), error);
    if (!(error < 1e-8)) return 1;
  }
  return 0;
}
