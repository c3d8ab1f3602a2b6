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
  options.iterative.tolerance = 1e-13;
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

/// Every registered backend; one the build does not have (registered so that asking for it says
/// so: cholmod, petsc) is skipped with that message.
class Backend : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    try {
      make_linear_solver(options_for(GetParam()));
    } catch (const InvalidArgument& e) {
      if (std::string(e.what()).find("is not available") != std::string::npos) GTEST_SKIP() << e.what();
      throw;
    }
  }
};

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

// The factor's size: a dense n x n matrix is one supernode of n x n values in CHOLMOD (also when
// split: the halves' bordered blocks and the separator's dense factor) and n (n - 1) / 2 entries
// below the diagonal plus n pivots in ldlt; a tridiagonal one has n - 1 + n in ldlt. cg has none.
TEST(Backends, DirectSolversReportTheEntriesTheirFactorStores) {
  auto entries = [](const std::string& config, const Eigen::SparseMatrix<double>& A) -> long long {
    std::unique_ptr<LinearSolver> solver = make_linear_solver(parse_solver_config(config));
    EXPECT_TRUE(solver->analyze(A).success) << config;
    const SolverStatus status = solver->factorize(A);
    EXPECT_TRUE(status.success) << config << ": " << status.message;
    return status.factor_entries ? *status.factor_entries : -1;
  };
  const int n = 12;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Constant(n, n, 1.0);
  dense.diagonal().array() += n;
  const Eigen::SparseMatrix<double> A = dense.sparseView();
  Eigen::SparseMatrix<double> T(n, n);
  for (int i = 0; i < n; ++i) {
    T.insert(i, i) = 2.0;
    if (i + 1 < n) {
      T.insert(i + 1, i) = -1.0;
      T.insert(i, i + 1) = -1.0;
    }
  }
  T.makeCompressed();
  EXPECT_EQ(entries("ldlt", A), n * (n - 1) / 2 + n);
  EXPECT_EQ(entries("ldlt", T), (n - 1) + n);
  EXPECT_EQ(entries("cg", A), -1);
  const auto names = linear_solver_names();
  if (std::find(names.begin(), names.end(), "cholmod") == names.end()) GTEST_SKIP() << "this build has no cholmod backend";
  EXPECT_EQ(entries("cholmod:split=never", A), n * n);
  // Split, on a 60 x 60 grid Laplacian: at least the lower triangle's entries, and more than the
  // separator's three dense s x s blocks alone.
  const int g = 60;
  std::vector<Eigen::Triplet<double>> grid;
  for (int j = 0; j < g; ++j)
    for (int i = 0; i < g; ++i) {
      const int p = j * g + i;
      grid.emplace_back(p, p, 4.5);
      if (i + 1 < g) grid.insert(grid.end(), {{p, p + 1, -1.0}, {p + 1, p, -1.0}});
      if (j + 1 < g) grid.insert(grid.end(), {{p, p + g, -1.0}, {p + g, p, -1.0}});
    }
  Eigen::SparseMatrix<double> G(g * g, g * g);
  G.setFromTriplets(grid.begin(), grid.end());
  const long long split = entries("cholmod:split=always", G);
  EXPECT_GE(split, (G.nonZeros() + g * g) / 2);
  EXPECT_GT(split, 3LL * g * g);  // the separator of a g x g grid has about g unknowns
}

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
  EXPECT_EQ(o.iterative.tolerance, 1e-6);
  EXPECT_EQ(o.iterative.max_iterations, 50);
  EXPECT_EQ(o.iterative.preconditioner, "jacobi");
  EXPECT_FALSE(o.iterative.warm_start);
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
  // The warm start is explicit: the state (here the previous solution; ASAP's targets do not
  // depend on it) is where cg starts.
  const MinimizerResult again = warm.solve(f.positions(3.0), Eigen::MatrixXd(), first.positions);
  ASSERT_TRUE(first.status.success && again.status.success);
  EXPECT_GT(first.status.iterations, 5);
  EXPECT_LE(again.status.iterations, 1);  // started from the previous solution
}

TEST(Backends, OptionsSayWhichOneIsWrong) {
  SolverOptions options;
  EXPECT_TRUE(options.is_valid());
  std::string error = "unchanged";
  EXPECT_TRUE(options.is_valid(&error));
  EXPECT_EQ(error, "");
  options.iterative.tolerance = 1e300;
  EXPECT_EQ(options.validate(), "iterative.tolerance must be in (0, 1), got 1e+300");
  EXPECT_FALSE(options.is_valid(&error));
  EXPECT_EQ(error, options.validate());
  options = SolverOptions{};
  options.iterative.max_iterations = 0;
  EXPECT_EQ(options.validate(), "iterative.max_iterations must be >= 1, got 0");
  options = SolverOptions{};
  options.direct.singular_pivot_ratio = 1.0;
  EXPECT_EQ(options.validate(), "direct.singular_pivot_ratio must be in [0, 1), got 1");
  options = SolverOptions{};
  options.iterative.preconditioner = "amg";
  EXPECT_EQ(options.validate(), "iterative.preconditioner must be ichol or jacobi, got 'amg'");
  EXPECT_THROW(make_linear_solver(options), InvalidArgument);

  auto parse_error = [](const std::string& config) {
    try {
      parse_solver_config(config);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(parse_error("cg:tolerance=1e300"), "solver config 'cg:tolerance=1e300': iterative.tolerance must be in (0, 1), got 1e+300");
  EXPECT_EQ(parse_error("cg:max_iterations=0"), "solver config: bad max_iterations '0' (an integer >= 1)");
  EXPECT_EQ(parse_error("cg:tolerance="), "solver config: bad tolerance '' (a number)");
  EXPECT_EQ(parse_error("cg:colour=red"),
            "solver config: unknown key 'colour' (known: tolerance, max_iterations, preconditioner, warm_start, "
            "singular_pivot_ratio)");
}

TEST(Backends, ConfigStringRoundTrips) {
  for (const std::string config : {"auto", "ldlt:singular_pivot_ratio=1e-9", "cg:tolerance=1e-10,preconditioner=jacobi",
                                   "cg:tolerance=0.1,max_iterations=7,warm_start=false", "cholmod:singular_pivot_ratio=0"}) {
    const SolverOptions options = parse_solver_config(config);
    const std::string written = solver_config_string(options);
    EXPECT_EQ(parse_solver_config(written), options) << config << " -> " << written;
    EXPECT_EQ(solver_config_string(parse_solver_config(written)), written);
  }
  SolverOptions odd;
  odd.name = "cg";
  odd.iterative.tolerance = 1.0 / 3.0;
  odd.direct.singular_pivot_ratio = 2.0 / 7.0 * 1e-12;
  EXPECT_EQ(parse_solver_config(solver_config_string(odd)), odd);
  EXPECT_EQ(solver_config_string(SolverOptions{}),
            "auto:tolerance=1e-10,max_iterations=10000,preconditioner=ichol,warm_start=true,singular_pivot_ratio=1e-12");
}

/// A user's backend with its own option: ldlt under another name that records its 'fill' key.
class RecordingSolver final : public LinearSolver {
 public:
  explicit RecordingSolver(const SolverOptions& options)
      : fill(options.backend.count("fill") ? options.backend.at("fill") : "default"), inner_(make_linear_solver(parse_solver_config("ldlt"))) {}
  std::string name() const override { return "recording"; }
  std::string fill;

 private:
  SolverStatus do_analyze(const Eigen::SparseMatrix<double>& m) override { return inner_->analyze(m); }
  SolverStatus do_factorize(const Eigen::SparseMatrix<double>& m) override { return inner_->factorize(m); }
  SolverStatus do_solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const override { return inner_->solve(b, x); }
  std::unique_ptr<LinearSolver> inner_;
};

TEST(Backends, UserBackendsDeclareTheirOwnOptionKeys) {
  register_linear_solver(
      "test_recording", [](const SolverOptions& o) { return std::make_unique<RecordingSolver>(o); }, {"fill"});
  struct Unregister {  // other tests list the registry's names
    ~Unregister() { unregister_linear_solver("test_recording"); }
  } unregister;
  EXPECT_EQ(linear_solver_names().back(), "test_recording");
  EXPECT_EQ(linear_solver_option_keys("test_recording"), std::vector<std::string>{"fill"});
  const SolverOptions options = parse_solver_config("test_recording:fill=10,tolerance=1e-6");
  EXPECT_EQ(options.backend.at("fill"), "10");
  EXPECT_EQ(parse_solver_config(solver_config_string(options)), options);
  auto solver = make_linear_solver(options);
  EXPECT_EQ(dynamic_cast<RecordingSolver&>(*solver).fill, "10");
  // The key is the backend's own: other solvers do not take it.
  EXPECT_THROW(parse_solver_config("ldlt:fill=10"), InvalidArgument);
  SolverOptions stray = parse_solver_config("ldlt");
  stray.backend["fill"] = "10";
  EXPECT_THROW(make_linear_solver(stray), InvalidArgument);
  EXPECT_THROW(register_linear_solver("bad", [](const SolverOptions& o) { return std::make_unique<RecordingSolver>(o); },
                                      {"tolerance"}),
               InvalidArgument);
  EXPECT_FALSE(unregister_linear_solver("bad"));
  // The non-virtual interface counts the user's factorisations too.
  const Eigen::SparseMatrix<double> A = Eigen::MatrixXd::Identity(3, 3).sparseView();
  ASSERT_TRUE(solver->analyze(A).success);
  ASSERT_TRUE(solver->factorize(A).success && solver->factorize(A).success);
  EXPECT_EQ(solver->factorization_count(), 2);
}

TEST(Backends, NamesAreCheckedWithoutMakingASolver) {
  int made = 0;
  register_linear_solver("test_counted", [&made](const SolverOptions& o) {
    ++made;
    return std::make_unique<RecordingSolver>(o);
  }, {"fill"});
  struct Unregister {
    ~Unregister() { unregister_linear_solver("test_counted"); }
  } unregister;
  EXPECT_EQ(parse_registered_solver_config("test_counted:fill=3").backend.at("fill"), "3");
  check_linear_solver(parse_solver_config("test_counted"));
  EXPECT_EQ(made, 0);  // checked against the registry, no backend built
  EXPECT_THROW(parse_registered_solver_config("umfpack"), InvalidArgument);
  SolverOptions stray = parse_solver_config("ldlt");
  stray.backend["fill"] = "10";
  EXPECT_THROW(check_linear_solver(stray), InvalidArgument);
  make_linear_solver(parse_solver_config("test_counted"));
  EXPECT_EQ(made, 1);
}

TEST(Backends, QuadraticProblemTakesAUserSolver) {
  const Fixture f;
  const RowMatrix E = assemble_operator(f.energy);
  Constraints constraints;
  for (Index v : f.handles)
    for (int c = 0; c < 2; ++c) constraints.hard.push_back(2 * v + c);
  EXPECT_THROW(QuadraticProblem(E, f.norm, constraints, std::unique_ptr<LinearSolver>()), InvalidArgument);
  const QuadraticProblem mine(E, f.norm, constraints, std::make_unique<RecordingSolver>(SolverOptions{}));
  const QuadraticProblem builtin(E, f.norm, constraints, options_for("ldlt"));
  ASSERT_TRUE(mine.factorization_status().success);
  EXPECT_EQ(mine.solver().name(), "recording");
  EXPECT_EQ(mine.factorization_count(), 1);
  Eigen::MatrixXd values(10, 1);
  const Eigen::MatrixXd p = f.positions(3.0);
  for (int h = 0; h < 5; ++h) values.block(2 * h, 0, 2, 1) = p.row(h).transpose();
  const Eigen::MatrixXd c = Eigen::MatrixXd::Zero(E.rows(), 1);
  EXPECT_EQ(mine.solve(c, values).solution, builtin.solve(c, values).solution);
  // An initial guess of the wrong shape is misuse.
  EXPECT_THROW(mine.solve(c, values, Eigen::MatrixXd(), Eigen::MatrixXd::Zero(3, 1)), InvalidArgument);
}

}  // namespace
}  // namespace sqe
