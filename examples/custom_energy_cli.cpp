// A program of its own: it registers a new energy and runs the sqe command line with it, so
// `deform --energy uniform-scale`, `compare --methods uniform-scale`, `--beta auto`,
// `deform --reference ceres` and `energies` all take it without a library edit:
//   example_custom_energy_cli deform bar.obj --handles h.txt --energy uniform-scale:scale=1.5 --out out.obj
// docs/custom-energy.md quotes the region between the snippet markers.
#include "sqe/backends.h"
#include "sqe/cli.h"
#include "sqe/core.h"
#include "sqe/energies/builtin_energies.h"
#ifdef SQE_WITH_REFERENCES
#include "sqe/references/energy_reference.h"
#endif

// [snippet:registered-energy]
// Uniform growth: every triangle's deformation gradient F_t = G_t U_t should be s I, the rest
// shape scaled by s (a Poisson problem, eq. 15-16, with the target s I). Per coordinate: n = 2
// components, k = 3 vertices, d = 2 columns; column c of the residual is G_t u_c - s e_c.
class UniformScale final : public sqe::ResidualEnergy<UniformScale, 2, 3, 2, sqe::EnergyForm::per_coordinate> {
 public:
  UniformScale(sqe::Mesh mesh, double scale) : ResidualEnergy(std::move(mesh)), gradients_(mesh_), scale_(scale) {}

  template <class T>
  void residual(sqe::Index t, const Eigen::Matrix<T, 3, 2>& U, const Eigen::MatrixXd& /*state*/,
                Eigen::Matrix<T, 2, 2>& r) const {
    r = gradients_.fixed<2, 3>(t).cast<T>() * U - T(scale_) * Eigen::Matrix<T, 2, 2>::Identity();
  }

 private:
  sqe::ElementGradients gradients_;  // G_t of every triangle, computed once
  double scale_;
};

void register_uniform_scale() {
  sqe::EnergyDescription d;
  d.name = "uniform-scale";
  d.mesh_kind = sqe::MeshKind::planar;
  d.summary = "grow every triangle by the factor s (Poisson with target s I)";
  d.solve = sqe::EnergySolve::linear;
  d.options = {{"scale", "the growth factor s", 1.0, 0.1, 10.0}};
  auto make = [](const sqe::Mesh& mesh, const sqe::EnergyParameters& p) { return UniformScale(mesh, p.at("scale")); };
  d.make = [make](const sqe::Mesh& mesh, const sqe::EnergyParameters& p) -> std::unique_ptr<sqe::Energy> {
    return std::make_unique<UniformScale>(make(mesh, p));
  };
#ifdef SQE_WITH_REFERENCES
  d.reference = sqe::ceres_reference<UniformScale>(make);  // the residual is exact: Ceres for free
#endif
  sqe::register_energy(d);
}
// [/snippet:registered-energy]

int main(int argc, char** argv) {
  register_uniform_scale();
  return sqe::cli::run(argc, argv);
}
