// The planar edit session: after handles are added, removed and moved, its solution is that of
// deform_planar with the handles of the moment, on one factorisation.
#include "sqe/apps/planar_edit_session.h"
#include "sqe/errors.h"
#include "test_support.h"

namespace sqe {
namespace {

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

HandleSet handles_at(const Mesh& mesh, const std::vector<Index>& vertices, double shift) {
  HandleSet h{vertices, Eigen::MatrixXd(static_cast<Index>(vertices.size()), 2)};
  for (size_t k = 0; k < vertices.size(); ++k)
    h.positions.row(static_cast<Index>(k)) = mesh.vertices.row(vertices[k]) + Eigen::RowVector2d(shift * k, 0.5 * shift);
  return h;
}

TEST(PlanarEditSession, EditsMatchDeformPlanarWithTheHandlesOfTheMoment) {
  const Mesh mesh = test::jittered_grid(12, 9, 21);  // 130 vertices, vertex (i, j) = 13 j + i
  for (const std::string energy : {"asap", "poisson"}) {
    PlanarDeformOptions options;
    options.energy = energy;
    options.norm.beta = 0.3;
    options.solver = parse_solver_config("cholmod");
    PlanarEditSession session(mesh, handles_at(mesh, {0, 12, 117}, 0.3), options);
    auto check = [&](const char* step) {
      const Eigen::MatrixXd expected = deform_planar(mesh, session.handles(), options).result.positions;
      EXPECT_LT(relative_difference(session.solve(), expected), 1e-9) << energy << ", " << step;
    };
    check("construction");
    session.add_handles(handles_at(mesh, {60, 129}, -0.2));
    check("added 60 and 129");
    session.remove_handles({12});
    check("removed 12");
    Eigen::MatrixXd moved = session.handles().positions;
    moved(2, 1) += 1.5;
    session.move_handles(moved);
    check("moved 60");
    session.remove_handles({0, 129});
    EXPECT_EQ(session.handles().vertices, (std::vector<Index>{117, 60}));
    check("removed 0 and 129");
    EXPECT_EQ(session.factorization_count(), 1);
  }
}

TEST(PlanarEditSession, BadEdits) {
  const Mesh mesh = test::jittered_grid(6, 5, 22);  // 42 vertices
  PlanarDeformOptions options;
  PlanarEditSession session(mesh, handles_at(mesh, {0, 6}, 0.1), options);
  auto message = [&](auto&& edit) {
    try {
      edit();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message([&] { session.add_handles(handles_at(mesh, {6}, 0.0)); }), "add_handles: vertex 6 is a handle already");
  const HandleSet out_of_range{{42}, Eigen::MatrixXd::Zero(1, 2)};  // no vertex 42 to take a position from
  EXPECT_EQ(message([&] { session.add_handles(out_of_range); }),
            "add_handles: vertex 42 out of range [0, 42)");
  EXPECT_EQ(message([&] { session.remove_handles({5}); }), "remove_handles: vertex 5 is not a handle");
  EXPECT_EQ(message([&] { session.remove_handles({6}); }),
            "remove_handles: vertices 6: remove hard vertices: 1 of 1 connected components is left floating by the "
            "constraints: component 0 (42 vertices, e.g. vertex 0) has 1 constrained vertices, the energy needs 2");
  EXPECT_EQ(message([&] { session.move_handles(Eigen::MatrixXd::Zero(3, 2)); }),
            "move_handles: positions are 3 x 2, expected 2 x 2 (one row per handle, in the order of handles())");
  EXPECT_EQ(session.handles().vertices, (std::vector<Index>{0, 6}));
  options.energy = "arap";
  EXPECT_THROW(PlanarEditSession(mesh, handles_at(mesh, {0, 6}, 0.1), options), InvalidArgument);
}

}  // namespace
}  // namespace sqe
