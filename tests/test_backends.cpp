// Every backend passes the same conformance checks: agreement with the others on one constrained
// problem (also with several right-hand sides), no refactorisation for new values, failures as
// statuses. Tolerance: 1e-9 relative to the mesh size (cg runs to a 1e-13 relative residual).
#include "sqe/linear_solver.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "test_support.h"

namespace sqe {
namespace {

SolverOptions options_for(const std::string& name) {
  SolverOptions options = parse_solver_config(name);
  options.tolerance = 1e-13;
  return options;
}

struct Fixture {
  Mesh mesh = test::jittered_grid(30, 20, 9);
  AsapEnergy energy{mesh};
  SmoothingNorm norm{mesh, SmoothingNormOptions{0.3, {}, false}};
  std::vector<Index> handles = {0, 30, 20 * 31, 20 * 31 + 30, 10 * 31 + 15};  // corners and an interior vertex
  Eigen::MatrixXd positions(double lift) const {
    Eigen::MatrixXd p(5, 2);
    p << 0, 0, 30, 0, 0, 20, 30, 20, 15 + lift, 10 + 2 * lift;
    return p;
  }
};

Eigen::MatrixXd reference_solution(const Fixture& f, double lift) {
  const EnergyMinimizer ldlt(f.energy, f.norm, {f.handles, {}, {}}, options_for("ldlt"));
  return ldlt.solve(f.positions(lift)).positions;
}

class Backend : public ::testing::TestWithParam<std::string> {};

TEST_P(Backend, AgreesWithTheOthersAndReusesTheFactorisation) {
  const Fixture f;
  const EnergyMinimizer minimizer(f.energy, f.norm, {f.handles, {}, {}}, options_for(GetParam()));
  ASSERT_TRUE(minimizer.factorization_status().success) << minimizer.factorization_status().message;
  const double size = bounding_box_diagonal(f.mesh.vertices);
  for (double lift : {3.0, -2.0, 7.5}) {
    const MinimizerResult result = minimizer.solve(f.positions(lift));
    ASSERT_TRUE(result.status.success) << result.status.message;
    const double error = (result.positions - reference_solution(f, lift)).cwiseAbs().maxCoeff() / size;
    EXPECT_LT(error, 1e-9) << GetParam() << " lift " << lift;
    // The interior handle is interpolated exactly.
    EXPECT_EQ(result.positions.row(f.handles[4]), f.positions(lift).row(4));
  }
  EXPECT_EQ(minimizer.problem().factorization_count(), 1);
}

TEST_P(Backend, SeveralRightHandSidesAtOnce) {
  const Fixture f;
  const RowMatrix E = assemble_operator(f.energy);
  Constraints constraints;
  for (Index v : f.handles)
    for (int c = 0; c < 2; ++c) constraints.hard.push_back(2 * v + c);
  const QuadraticProblem problem(E, f.norm, constraints, options_for(GetParam()));
  Eigen::MatrixXd values(10, 3);
  for (int k = 0; k < 3; ++k) {
    const Eigen::MatrixXd p = f.positions(2.0 * k);
    for (int h = 0; h < 5; ++h) values.block(2 * h, k, 2, 1) = p.row(h).transpose();
  }
  Eigen::MatrixXd targets = Eigen::MatrixXd::Zero(E.rows(), 3);
  targets.col(2).setConstant(0.1);  // a non-zero target too
  const SolveResult together = problem.solve(targets, values);
  ASSERT_TRUE(together.status.success) << together.status.message;
  for (int k = 0; k < 3; ++k) {
    const SolveResult alone = problem.solve(targets.col(k), values.col(k));
    ASSERT_TRUE(alone.status.success);
    EXPECT_LT((alone.solution - together.solution.col(k)).cwiseAbs().maxCoeff(), 1e-9 * 40) << "column " << k;
  }
  EXPECT_EQ(problem.factorization_count(), 1);
}

TEST_P(Backend, ReportsFailuresAsStatus) {
  // An indefinite matrix: direct solvers must refuse it, cg must not claim convergence.
  Eigen::SparseMatrix<double> A(3, 3);
  A.insert(0, 0) = 1.0;
  A.insert(1, 1) = -2.0;
  A.insert(2, 2) = 1.0;
  A.insert(0, 1) = A.insert(1, 0) = 0.5;
  A.makeCompressed();
  auto solver = make_linear_solver(options_for(GetParam()));
  ASSERT_TRUE(solver->analyze(A).success);
  const SolverStatus factored = solver->factorize(A);
  Eigen::MatrixXd x;
  const SolverStatus solved = factored.success ? solver->solve(Eigen::MatrixXd::Ones(3, 1), x) : factored;
  if (GetParam().rfind("cg", 0) == 0) {
    if (solved.success) {  // converged: then it must really be a solution
      EXPECT_LT((A * x - Eigen::MatrixXd::Ones(3, 1)).norm(), 1e-10);
    } else {
      EXPECT_FALSE(solved.message.empty());
    }
  } else {
    EXPECT_FALSE(factored.success);
    EXPECT_NE(factored.message.find("not positive definite"), std::string::npos) << factored.message;
    EXPECT_FALSE(solver->solve(Eigen::MatrixXd::Ones(3, 1), x).success);
  }
}

std::vector<std::string> backend_configs() {
  std::vector<std::string> configs = linear_solver_names();
  configs.push_back("cg:preconditioner=jacobi");
  return configs;
}

INSTANTIATE_TEST_SUITE_P(AllBackends, Backend, ::testing::ValuesIn(backend_configs()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param == "cg:preconditioner=jacobi" ? std::string("cg_jacobi") : info.param;
                         });

TEST(Backends, UnknownNameListsTheKnownOnes) {
  try {
    make_linear_solver(parse_solver_config("umfpack"));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.what(), "unknown solver 'umfpack'; known solvers: " + join_names(linear_solver_names()));
  }
  EXPECT_THROW(parse_solver_config("cg:tolerance=abc"), InvalidArgument);
  EXPECT_THROW(parse_solver_config("cg:colour=red"), InvalidArgument);
  EXPECT_THROW(make_linear_solver(parse_solver_config("cg:preconditioner=amg")), InvalidArgument);
  const SolverOptions o = parse_solver_config("cg:tolerance=1e-6,max_iterations=50,preconditioner=jacobi,warm_start=false");
  EXPECT_EQ(o.name, "cg");
  EXPECT_EQ(o.tolerance, 1e-6);
  EXPECT_EQ(o.max_iterations, 50);
  EXPECT_EQ(o.preconditioner, "jacobi");
  EXPECT_FALSE(o.warm_start);
}

TEST(Backends, CgReportsNonConvergenceAndWarmStarts) {
  const Fixture f;
  SolverOptions capped = options_for("cg:preconditioner=jacobi,max_iterations=3");
  const EnergyMinimizer few(f.energy, f.norm, {f.handles, {}, {}}, capped);
  const MinimizerResult failed = few.solve(f.positions(3.0));
  EXPECT_FALSE(failed.status.success);
  EXPECT_NE(failed.status.message.find("cg: no convergence in 3 iterations"), std::string::npos) << failed.status.message;

  const EnergyMinimizer warm(f.energy, f.norm, {f.handles, {}, {}}, options_for("cg"));
  const MinimizerResult first = warm.solve(f.positions(3.0));
  const MinimizerResult again = warm.solve(f.positions(3.0));
  ASSERT_TRUE(first.status.success && again.status.success);
  EXPECT_GT(first.status.iterations, 5);
  EXPECT_LE(again.status.iterations, 1);  // started from the previous solution
}

}  // namespace
}  // namespace sqe
