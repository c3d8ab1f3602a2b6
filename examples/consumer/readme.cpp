// The README's library example, built against the umbrella target sqe::sqe (in the tree and, by
// the test suite, out of tree against an installed sqe). Writes its own input mesh first.
#include <cstdio>

#include <sqe/sqe.h>

int main() {
  sqe::write_obj("shape.obj", sqe::planar_grid(30, 10, 3.0, 1.0));
  // The left end stays, the right end moves up by one.
  std::vector<sqe::Index> handle_vertices;
  Eigen::MatrixXd handle_positions(22, 2);
  for (int row = 0; row <= 10; ++row) {
    const sqe::Index left = row * 31, right = row * 31 + 30;
    handle_vertices.push_back(left);
    handle_vertices.push_back(right);
    handle_positions.row(2 * row) << 0.0, row / 10.0;
    handle_positions.row(2 * row + 1) << 3.0, 1.0 + row / 10.0;
  }
  // [snippet:readme]
  const sqe::Mesh rest = sqe::to_planar(sqe::read_mesh("shape.obj").mesh);
  sqe::validate_mesh(rest, "shape.obj");
  const sqe::AsapEnergy asap(rest);
  const sqe::SmoothingNorm norm(rest, {/*beta=*/0.2});  // W_n, once per mesh and beta
  const sqe::EnergyMinimizer minimizer(asap, norm, sqe::VertexConstraints::hard(handle_vertices),
                                       sqe::parse_solver_config("cholmod"));
  const sqe::MinimizerResult r = minimizer.solve(handle_positions);  // |handles| x 2
  // r.positions (|V| x 2), r.integral_energy (E_P), r.variation_energy (E_R), r.element_energy
  // [/snippet:readme]
  if (!r.status.success) {
    std::fprintf(stderr, "%s\n", r.status.message.c_str());
    return 1;
  }
  std::printf("E_P = %.6g, E_R = %.6g\n", r.integral_energy, r.variation_energy);
  // The handles are met exactly and a pure shear-free translation of the right end keeps E_P small.
  return (r.positions.row(30) - handle_positions.row(1)).norm() < 1e-9 ? 0 : 1;
}
