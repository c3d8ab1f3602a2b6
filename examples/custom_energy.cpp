// A user-defined energy in sqe: fit a scalar function to prescribed per-triangle gradients
// (a Poisson problem, eq. 15-16 of the paper), regularised by W_n, solved by every backend.
// docs/custom-energy.md quotes the regions between the snippet markers.
#include <cstdio>

#include "sqe/backends.h"
#include "sqe/energy_minimizer.h"
#include "sqe/gradient_operator.h"
#include "sqe/mesh_generators.h"

// [snippet:energy]
// Per-coordinate energy: n = 2 components per triangle (the gradient), d = 1 column.
// Local operator: G_t (2 x 3, eq. 12); target: the gradient we want on triangle t.
class GradientFit final : public sqe::Energy {
 public:
  explicit GradientFit(sqe::Mesh mesh) : mesh_(std::move(mesh)) {}
  const sqe::Mesh& mesh() const override { return mesh_; }
  int components() const override { return 2; }
  int coordinates() const override { return 1; }
  sqe::EnergyForm form() const override { return sqe::EnergyForm::per_coordinate; }
  void local_operator(sqe::Index t, sqe::LocalMatrix& op) const override { op = sqe::element_gradient(mesh_, t); }
  void local_target(sqe::Index t, const Eigen::MatrixXd&, sqe::LocalMatrix& target) const override {
    // A target that is no gradient at all (its curl is 1) and jumps at x = 0.5: the fit keeps
    // a residual, which W_n spreads out for beta > 0.
    const double x = (mesh_.vertices(mesh_.elements(t, 0), 0) + mesh_.vertices(mesh_.elements(t, 1), 0) +
                      mesh_.vertices(mesh_.elements(t, 2), 0)) / 3.0;
    target.resize(2, 1);
    target << (x < 0.5 ? 1.0 : 3.0), x;
  }

 private:
  sqe::Mesh mesh_;
};
// [/snippet:energy]

int main() {
  // [snippet:solve]
  const sqe::Mesh mesh = sqe::planar_grid(40, 20, 1.0, 0.5);
  const GradientFit energy(mesh);
  std::printf("%-6s %-8s %12s %12s %8s\n", "beta", "solver", "E_P", "E_R", "u(1,0)");
  for (double beta : {0.0, 0.3}) {
    sqe::SmoothingNormOptions norm_options;
    norm_options.beta = beta;
    const sqe::SmoothingNorm norm(mesh, norm_options);  // W_n: once per mesh and beta
    for (const char* solver : {"ldlt", "cholmod", "cg"}) {
      // Pin u = 0 at the bottom-left corner; the constant is the energy's only kernel.
      const sqe::EnergyMinimizer minimizer(energy, norm, sqe::VertexConstraints::hard({0}),
                                           sqe::parse_solver_config(solver));
      const sqe::MinimizerResult r = minimizer.solve(Eigen::MatrixXd::Zero(1, 1));
      if (!r.status.success) {
        std::fprintf(stderr, "%s failed: %s\n", solver, r.status.message.c_str());
        return 1;
      }
      std::printf("%-6.1f %-8s %12.6g %12.6g %8.5f\n", beta, solver, r.integral_energy, r.variation_energy,
                  r.positions(40, 0));
    }
  }
  // [/snippet:solve]
  return 0;
}
