// Hard-constraint edits without refactorisation: after every edit the solution equals that of a
// QuadraticProblem built afresh with the edited constraints; no edit factorises; bad edits throw.
#include <Eigen/Dense>

#include "sqe/editable_quadratic_problem.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/smoothing_norm.h"
#include "sqe/assembly.h"
#include "test_support.h"

namespace sqe {
namespace {

using test::random_matrix;

/// Both unknowns of each vertex (coupled planar energies: unknown 2 v + c).
std::vector<Index> planar_unknowns(std::initializer_list<Index> vertices) {
  std::vector<Index> u;
  for (Index v : vertices) u.insert(u.end(), {2 * v, 2 * v + 1});
  return u;
}

/// max |a - b| / max |b|.
double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

/// Solves `edited` and a fresh QuadraticProblem with its constraints for the same data; returns
/// the relative difference.
double difference_to_fresh(const EditableQuadraticProblem& edited, const RowMatrix& E, const Norm& norm,
                           const std::string& solver, Index columns, unsigned seed) {
  const Constraints k = edited.constraints();
  const Eigen::MatrixXd c = random_matrix(E.rows(), columns, seed);
  const Eigen::MatrixXd values = random_matrix(static_cast<Index>(k.hard.size()), columns, seed + 1);
  const Eigen::MatrixXd soft = random_matrix(static_cast<Index>(k.soft.size()), columns, seed + 2);
  const QuadraticProblem fresh(E, norm, k, parse_solver_config(solver));
  const SolveResult expected = fresh.solve(c, values, soft);
  const SolveResult result = edited.solve(c, values, soft);
  EXPECT_TRUE(expected.status.success) << expected.status.message;
  EXPECT_TRUE(result.status.success) << result.status.message;
  if (!expected.status.success || !result.status.success) return 1.0;
  for (size_t h = 0; h < k.hard.size(); ++h)
    EXPECT_EQ(result.solution.row(k.hard[h]), values.row(static_cast<Index>(h))) << "hard unknown " << k.hard[h];
  return relative_difference(result.solution, expected.solution);
}

class EditableQuadraticProblemTest : public ::testing::TestWithParam<std::string> {};

TEST_P(EditableQuadraticProblemTest, CoupledEditsMatchAFreshProblem) {
  const Mesh mesh = test::jittered_grid(12, 10, 7);  // 143 vertices, vertex (i, j) = 13 j + i
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh, {0.3, {}, false});
  const RowMatrix E = assemble_operator(asap);
  Constraints k;
  k.hard = planar_unknowns({0, 12, 130});
  k.hard.push_back(2 * 71);  // one coordinate of an interior vertex
  k.soft = planar_unknowns({40, 100});
  k.soft_weights = {5.0, 5.0, 0.5, 0.5};
  EditableQuadraticProblem problem(E, norm, k, parse_solver_config(GetParam()));
  ASSERT_TRUE(problem.factorization_status().success);
  EXPECT_LT(difference_to_fresh(problem, E, norm, GetParam(), 1, 1), 1e-12);

  problem.add_hard(planar_unknowns({66}));  // one interior vertex
  EXPECT_EQ(problem.extra_unknowns(), 2);
  EXPECT_LT(difference_to_fresh(problem, E, norm, GetParam(), 1, 10), 1e-9);
  problem.add_hard(planar_unknowns({20, 33, 142}));  // three more, one on the boundary
  problem.add_hard({2 * 71 + 1});                    // the other coordinate of 71
  EXPECT_LT(difference_to_fresh(problem, E, norm, GetParam(), 2, 20), 1e-9);
  problem.remove_hard(planar_unknowns({12}));  // hard at construction: its row and column return
  EXPECT_EQ(problem.extra_unknowns(), 2 + 6 + 1 + 2);
  EXPECT_LT(difference_to_fresh(problem, E, norm, GetParam(), 1, 30), 1e-9);
  problem.remove_hard(planar_unknowns({33, 0}));  // an added vertex and a construction one
  EXPECT_LT(difference_to_fresh(problem, E, norm, GetParam(), 1, 40), 1e-9);
  problem.add_hard(planar_unknowns({12}));  // back: no longer extra
  EXPECT_EQ(problem.extra_unknowns(), 2 + 4 + 1 + 2);
  EXPECT_EQ(problem.hard().back(), 2 * 12 + 1);
  EXPECT_LT(difference_to_fresh(problem, E, norm, GetParam(), 1, 50), 1e-9);

  EXPECT_EQ(problem.factorization_count(), 1);
  EXPECT_EQ(problem.edit_solves(), 2 + 7 + 2 + 2);  // one back-substitution per new extra unknown
}

TEST_P(EditableQuadraticProblemTest, PerCoordinateEditsMatchAFreshProblem) {
  const Mesh mesh = test::jittered_grid(14, 9, 8);  // 150 vertices
  const SmoothingNorm norm(mesh, {0.4, {}, false});
  const RowMatrix G = gradient_operator(mesh);  // unknowns = vertices, 2 right-hand-side columns
  EditableQuadraticProblem problem(G, norm, {{0, 75}, {}, {}}, parse_solver_config(GetParam()));
  problem.add_hard({30});
  EXPECT_LT(difference_to_fresh(problem, G, norm, GetParam(), 2, 60), 1e-9);
  problem.remove_hard({0});
  EXPECT_LT(difference_to_fresh(problem, G, norm, GetParam(), 2, 70), 1e-9);
  problem.add_hard({149, 7, 100});
  problem.remove_hard({75});
  EXPECT_LT(difference_to_fresh(problem, G, norm, GetParam(), 3, 80), 1e-9);
  problem.remove_hard({30, 149, 7});  // only 100 is left, and 0 and 75 are free again
  EXPECT_EQ(problem.hard(), std::vector<Index>{100});
  EXPECT_LT(difference_to_fresh(problem, G, norm, GetParam(), 2, 90), 1e-9);
  EXPECT_EQ(problem.factorization_count(), 1);
}

INSTANTIATE_TEST_SUITE_P(Backends, EditableQuadraticProblemTest, ::testing::Values("ldlt", "cholmod"));

TEST(EditableQuadraticProblem, WithoutKeptColumnsTheSecondBackSubstitutionGivesTheSameSolution) {
  const Mesh mesh = test::jittered_grid(10, 8, 9);
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh, {0.3, {}, false});
  const RowMatrix E = assemble_operator(asap);
  const Constraints k{planar_unknowns({0, 10}), {}, {}};
  EditableQuadraticProblem kept(E, norm, k, parse_solver_config("ldlt"));
  EditOptions no_memory;
  no_memory.kept_columns_budget = 0;
  EditableQuadraticProblem recomputed(E, norm, k, parse_solver_config("ldlt"), no_memory);
  for (EditableQuadraticProblem* p : {&kept, &recomputed}) {
    p->add_hard(planar_unknowns({44, 50}));
    p->remove_hard(planar_unknowns({10}));
  }
  EXPECT_TRUE(kept.keeps_solved_columns());
  EXPECT_FALSE(recomputed.keeps_solved_columns());
  const Eigen::MatrixXd c = random_matrix(E.rows(), 1, 3), values = random_matrix(6, 1, 4);
  const SolveResult a = kept.solve(c, values), b = recomputed.solve(c, values);
  ASSERT_TRUE(a.status.success && b.status.success);
  EXPECT_LT(relative_difference(a.solution, b.solution), 1e-10);
  EXPECT_LT(difference_to_fresh(recomputed, E, norm, "ldlt", 1, 5), 1e-9);
}

TEST(EditableQuadraticProblem, BeyondTheExtraUnknownLimitItRefactorises) {
  const Mesh mesh = test::jittered_grid(10, 8, 10);
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh, {0.3, {}, false});
  const RowMatrix E = assemble_operator(asap);
  EditOptions options;
  options.max_extra_unknowns = 4;
  EditableQuadraticProblem problem(E, norm, {planar_unknowns({0, 10}), {}, {}}, parse_solver_config("cholmod"), options);
  problem.add_hard(planar_unknowns({44, 50}));  // p = 4: kept
  EXPECT_EQ(problem.factorization_count(), 1);
  EXPECT_EQ(problem.extra_unknowns(), 4);
  problem.add_hard(planar_unknowns({60}));  // p would be 6: refactorised for the current constraints
  EXPECT_EQ(problem.factorization_count(), 2);
  EXPECT_EQ(problem.extra_unknowns(), 0);
  EXPECT_EQ(problem.base().constraints().hard, problem.hard());
  EXPECT_LT(difference_to_fresh(problem, E, norm, "cholmod", 1, 6), 1e-12);
  problem.remove_hard(planar_unknowns({0}));  // edits go on from the new factorisation
  EXPECT_EQ(problem.factorization_count(), 2);
  EXPECT_LT(difference_to_fresh(problem, E, norm, "cholmod", 1, 7), 1e-9);
  problem.refactorize_for_edits();
  EXPECT_EQ(problem.factorization_count(), 3);
  EXPECT_EQ(problem.extra_unknowns(), 0);
}

TEST(EditableQuadraticProblem, BadEditsAreRefusedAndChangeNothing) {
  const Mesh mesh = test::jittered_grid(6, 5, 11);  // 42 vertices, 84 unknowns
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh, {0.3, {}, false});
  const RowMatrix E = assemble_operator(asap);
  EditableQuadraticProblem problem(E, norm, {planar_unknowns({0, 6}), {2 * 20}, {1.0}}, parse_solver_config("ldlt"));
  problem.add_hard(planar_unknowns({41}));
  const std::vector<Index> before = problem.hard();
  auto message = [&](auto&& edit) {
    try {
      edit();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message([&] { problem.add_hard({84}); }), "add_hard: unknown 84 out of range [0, 84)");
  EXPECT_EQ(message([&] { problem.add_hard({-1}); }), "add_hard: unknown -1 out of range [0, 84)");
  EXPECT_EQ(message([&] { problem.add_hard({3, 0}); }), "add_hard: unknown 0 is hard already");
  EXPECT_EQ(message([&] { problem.add_hard({82}); }), "add_hard: unknown 82 is hard already");
  EXPECT_EQ(message([&] { problem.add_hard({5, 5}); }), "add_hard: unknown 5 is listed twice");
  EXPECT_EQ(message([&] { problem.add_hard({40}); }),
            "add_hard: conflicting constraints: unknown 40 has a soft constraint");
  EXPECT_EQ(message([&] { problem.remove_hard({84}); }), "remove_hard: unknown 84 out of range [0, 84)");
  EXPECT_EQ(message([&] { problem.remove_hard({5}); }), "remove_hard: unknown 5 is not hard");
  EXPECT_EQ(message([&] { problem.remove_hard({0, 0}); }), "remove_hard: unknown 0 is listed twice");
  // Two handle vertices fix ASAP's similarities (4 directions); with one, a rotation and scaling
  // about it is free, of which the soft pull on x of vertex 20 fixes one direction.
  EXPECT_EQ(message([&] { problem.remove_hard(planar_unknowns({0, 6})); }),
            "remove_hard: removing unknowns 0, 1, 12 and 13 leaves the system singular (1 direction(s) without "
            "stiffness): the constraints left do not fix the energy's kernel");
  EXPECT_EQ(message([&] { problem.remove_hard(planar_unknowns({0, 6, 41})); }),
            "remove_hard: removing unknowns 0, 1, 12, 13, 82, ... (6 in all) leaves the system singular (3 direction(s) "
            "without stiffness): the constraints left do not fix the energy's kernel");
  EXPECT_EQ(problem.hard(), before);
  EXPECT_EQ(problem.factorization_count(), 1);
  EXPECT_LT(difference_to_fresh(problem, E, norm, "ldlt", 1, 8), 1e-9);
  problem.remove_hard(planar_unknowns({0}));  // 6 and 41 are enough
  EXPECT_LT(difference_to_fresh(problem, E, norm, "ldlt", 1, 9), 1e-9);

  EditOptions bad;
  bad.singular_tolerance = 0.0;
  EXPECT_THROW(EditableQuadraticProblem(E, norm, {planar_unknowns({0, 6}), {}, {}}, {}, bad), InvalidArgument);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Zero(E.rows(), 1);
  EXPECT_THROW(problem.solve(c, Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(1, 1)), InvalidArgument);
}

TEST(EditableQuadraticProblem, TheSingularityCheckHoldsOnALargerMesh) {
  // 50 x 50 quads: the stiffness left for a released handle far from the others is small but
  // far above round-off; a release that leaves a similarity free is refused.
  const Mesh mesh = test::jittered_grid(50, 50, 13);  // vertex (i, j) = 51 j + i
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh, {0.3, {}, false});
  const RowMatrix E = assemble_operator(asap);
  EditableQuadraticProblem problem(E, norm, {planar_unknowns({0, 50, 2600}), {}, {}}, parse_solver_config("cholmod"));
  problem.remove_hard(planar_unknowns({50}));  // two opposite corners are enough
  EXPECT_LT(difference_to_fresh(problem, E, norm, "cholmod", 1, 15), 1e-9);
  EXPECT_THROW(problem.remove_hard(planar_unknowns({2600})), InvalidArgument);
  problem.add_hard(planar_unknowns({1300}));
  problem.remove_hard(planar_unknowns({2600}));  // the centre and a corner
  EXPECT_LT(difference_to_fresh(problem, E, norm, "cholmod", 1, 16), 1e-9);
  EXPECT_EQ(problem.factorization_count(), 1);
}

TEST(EditableQuadraticProblem, AFactorisationThatFailedIsReplacedAtTheFirstEdit) {
  // One handle vertex cannot fix ASAP's similarities: the kept factorisation failed, so adding a
  // second one refactorises (there is nothing to edit from).
  const Mesh mesh = test::jittered_grid(6, 5, 12);
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh);
  const RowMatrix E = assemble_operator(asap);
  EditableQuadraticProblem problem(E, norm, {planar_unknowns({0}), {}, {}}, parse_solver_config("ldlt"));
  EXPECT_FALSE(problem.factorization_status().success);
  EXPECT_FALSE(problem.solve(Eigen::MatrixXd::Zero(E.rows(), 1), Eigen::MatrixXd::Zero(2, 1)).status.success);
  problem.add_hard(planar_unknowns({41}));
  EXPECT_TRUE(problem.factorization_status().success);
  EXPECT_EQ(problem.factorization_count(), 2);
  EXPECT_LT(difference_to_fresh(problem, E, norm, "ldlt", 1, 13), 1e-12);
}

TEST(EditableQuadraticProblem, DocsSnippet) {
  const Mesh mesh = planar_grid(20, 20, 20.0, 20.0);  // vertex (i, j) = 21 j + i
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh, {0.3, {}, false});
  const RowMatrix E = assemble_operator(asap);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Zero(E.rows(), 1);
  // [snippet:edit]
  // Handles: vertices 0 and 20 (unknowns 2 v and 2 v + 1 of a coupled planar energy).
  EditableQuadraticProblem problem(E, norm, {{0, 1, 40, 41}, {}, {}}, parse_solver_config("cholmod"));
  problem.add_hard({2 * 220, 2 * 220 + 1});  // a handle at the centre: no new factorisation
  problem.remove_hard({40, 41});              // vertex 20 is free again
  Eigen::MatrixXd values(4, 1);               // in the order of problem.hard(): 0, 1, 440, 441
  values << 0.0, 0.0, 10.0, 12.0;
  const SolveResult moved = problem.solve(c, values);
  // problem.factorization_count() == 1; moved equals QuadraticProblem(E, norm,
  // problem.constraints()).solve(c, values) to round-off.
  // [/snippet:edit]
  ASSERT_TRUE(moved.status.success);
  EXPECT_EQ(problem.factorization_count(), 1);
  EXPECT_EQ(problem.hard(), (std::vector<Index>{0, 1, 440, 441}));
  EXPECT_LT(difference_to_fresh(problem, E, norm, "cholmod", 1, 14), 1e-9);
  // ASAP (c = 0) is zero on similarities: 0 stays and the centre goes from (10, 10) to (10, 12),
  // z -> (1.1 + 0.1 i) z, so the freed corner (20, 0) goes to (22, 2).
  EXPECT_NEAR(moved.solution(2 * 20, 0), 22.0, 1e-9);
  EXPECT_NEAR(moved.solution(2 * 20 + 1, 0), 2.0, 1e-9);
}

}  // namespace
}  // namespace sqe
