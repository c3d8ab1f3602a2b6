// Peer comparison with CGAL 5.5's Surface_mesh_deformation: on the same surface, the
// same hard handles (the lowest 5% of the vertices along z fixed, the highest 5% rotated by 30
// degrees about the x axis through their centroid and moved by 0.1 of the height along x) and the
// same number of iterations, the set-up (CGAL: ROI, control vertices, preprocess; sqe: energy,
// W_n, EnergyMinimizer) and the time per local/global iteration of
//   - CGAL SPOKES_AND_RIMS (Chao et al. 2010; the energy of sqe's arap-spokes) and ORIGINAL_ARAP
//     (Sorkine-Alexa spokes only, clamped cotangent weights), each with CGAL's default solver
//     (Eigen::SparseLU, COLAMD) and with CHOLMOD (CholmodSupernodalLLT on the free block, see
//     FreeBlockCholmodTraits), deform(N, tolerance 0);
//   - sqe surface ARAP, energies arap (per-triangle) and arap-spokes, beta 0 and 0.2, solvers
//     cholmod and ldlt, minimize_local_global with N iterations from the rest pose (its first
//     local step gives R_i = I, so the first global step is CGAL's first iteration), all threads (2 here) and, for arap-spokes beta 0 cholmod, one thread and
//     without the target cache (every vertex rotation fitted once per incident triangle: what
//     the cache saves), and for arap-spokes cholmod beta 0 and 0.2 with only the
//     start and final state evaluated (LocalGlobalOptions::evaluate_every_iteration = false).
// sqe's time per iteration splits into the local step (targets), the global step (right-hand
// side and back-substitution) and the rest (the evaluation of every new state: residual and
// energies, which CGAL with tolerance 0 skips).
// Runs are interleaved: every round runs every method once, in an order that rotates; a ratio
// sqe / CGAL is taken within a round and the table shows the median over rounds. Then both
// spokes-and-rims methods run `agree` iterations from the same start and the bench prints their
// E_SR (evaluated by sqe for both) and the largest vertex distance between the two results.
//   sqe_bench_cgal_peer [MESH|torus:NU:NV] [rounds (5); 0: the breakdown only] [iterations (10)]
//                       [agree (200); 0: no agreement check]
// Prints Markdown tables (docs/benchmarks.md).
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_deformation.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "sqe/backends.h"
#include "sqe/energies/spokes_rims_arap.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/io/mesh_io.h"
#include "sqe/local_global.h"
#include "sqe/mesh_generators.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"

namespace {

using Clock = std::chrono::steady_clock;
using Kernel = CGAL::Simple_cartesian<double>;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using CgalVertex = CgalMesh::Vertex_index;

/// CGAL's sparse-solver traits with CHOLMOD. CGAL's ARAP matrix is not symmetric: a control
/// vertex's row is the identity row while the free rows couple to it. factor() keeps the
/// symmetric free-free block A_ff (rows with an off-diagonal entry) and factorises it with
/// CholmodSupernodalLLT; linear_solver() sets x_c = b_c and solves A_ff x_f = b_f - A_fc b_c.
class FreeBlockCholmodTraits {
 public:
  using NT = double;
  using Matrix = CGAL::Eigen_sparse_matrix<double>;
  using Vector = CGAL::Eigen_vector<double>;
  using Sparse = Eigen::SparseMatrix<double>;

  bool factor(const Matrix& A, double& D) {
    D = 1;
    const Sparse& a = A.eigen_object();
    const Eigen::Index n = a.rows();
    Sparse rows = a.transpose();  // column j of `rows` = row j of A
    free_index_.assign(static_cast<size_t>(n), -1);
    free_.clear();
    for (Eigen::Index r = 0; r < n; ++r)
      if (rows.col(r).nonZeros() > 1) {
        free_index_[static_cast<size_t>(r)] = static_cast<Eigen::Index>(free_.size());
        free_.push_back(r);
      }
    std::vector<Eigen::Triplet<double>> ff, fc;
    for (Eigen::Index j = 0; j < a.outerSize(); ++j)
      for (Sparse::InnerIterator it(a, j); it; ++it) {
        const Eigen::Index fr = free_index_[static_cast<size_t>(it.row())];
        if (fr < 0) continue;
        const Eigen::Index fcol = free_index_[static_cast<size_t>(j)];
        if (fcol >= 0) ff.emplace_back(fr, fcol, it.value());
        else fc.emplace_back(fr, j, it.value());
      }
    const auto nf = static_cast<Eigen::Index>(free_.size());
    Sparse a_ff(nf, nf);
    a_ff.setFromTriplets(ff.begin(), ff.end());
    a_fc_.resize(nf, n);
    a_fc_.setFromTriplets(fc.begin(), fc.end());
    solver_ = std::make_unique<Eigen::CholmodSupernodalLLT<Sparse>>();
    solver_->compute(a_ff);
    return solver_->info() == Eigen::Success;
  }

  bool linear_solver(const Vector& B, Vector& X) {
    Eigen::VectorXd constrained = B;
    for (Eigen::Index f : free_) constrained(f) = 0.0;
    Eigen::VectorXd b_f(static_cast<Eigen::Index>(free_.size()));
    for (size_t k = 0; k < free_.size(); ++k) b_f(static_cast<Eigen::Index>(k)) = B(free_[k]);
    b_f -= a_fc_ * constrained;
    const Eigen::VectorXd x_f = solver_->solve(b_f);
    X = constrained;
    for (size_t k = 0; k < free_.size(); ++k) X(free_[k]) = x_f(static_cast<Eigen::Index>(k));
    return solver_->info() == Eigen::Success;
  }

 private:
  std::vector<Eigen::Index> free_;
  std::vector<Eigen::Index> free_index_;
  Sparse a_fc_;
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Sparse>> solver_;
};

using DefaultSolver = CGAL::Default;

struct Handles {
  std::vector<sqe::Index> vertices;  // fixed first, then moved
  Eigen::MatrixXd positions;         // |handles| x 3
};

Handles bottom_fixed_top_moved(const sqe::Mesh& mesh) {
  const int up = 2;
  const sqe::Index n = mesh.vertex_count(), part = std::max<sqe::Index>(1, n / 20);
  std::vector<sqe::Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](sqe::Index a, sqe::Index b) { return mesh.vertices(a, up) < mesh.vertices(b, up); });
  const double height = mesh.vertices.col(up).maxCoeff() - mesh.vertices.col(up).minCoeff();
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  for (sqe::Index k = n - part; k < n; ++k) centroid += mesh.vertices.row(order[static_cast<size_t>(k)]);
  centroid /= static_cast<double>(part);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(30.0 * 3.14159265358979 / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::RowVector3d shift(0.1 * height, 0.0, 0.0);
  Handles h;
  h.positions.resize(2 * part, 3);
  for (sqe::Index k = 0; k < part; ++k) {
    const sqe::Index v = order[static_cast<size_t>(k)];
    h.vertices.push_back(v);
    h.positions.row(k) = mesh.vertices.row(v);
  }
  for (sqe::Index k = 0; k < part; ++k) {
    const sqe::Index v = order[static_cast<size_t>(n - part + k)];
    h.vertices.push_back(v);
    h.positions.row(part + k) = (R * (mesh.vertices.row(v) - centroid).transpose()).transpose() + centroid + shift;
  }
  return h;
}

CgalMesh to_cgal(const sqe::Mesh& mesh) {
  CgalMesh out;
  std::vector<CgalVertex> v;
  for (sqe::Index i = 0; i < mesh.vertex_count(); ++i)
    v.push_back(out.add_vertex(Kernel::Point_3(mesh.vertices(i, 0), mesh.vertices(i, 1), mesh.vertices(i, 2))));
  for (sqe::Index t = 0; t < mesh.element_count(); ++t)
    if (out.add_face(v[static_cast<size_t>(mesh.elements(t, 0))], v[static_cast<size_t>(mesh.elements(t, 1))],
                     v[static_cast<size_t>(mesh.elements(t, 2))]) == CgalMesh::null_face()) {
      std::fprintf(stderr, "CGAL refused triangle %ld (not manifold)\n", static_cast<long>(t));
      std::exit(1);
    }
  return out;
}

Eigen::MatrixXd positions_of(const CgalMesh& mesh) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  for (CgalVertex v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    out.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  return out;
}

struct Timing {
  double setup = 0;          // seconds
  double per_iteration = 0;  // seconds
  double local = 0, solve = 0;  // sqe: seconds per iteration in the local step and the global step
  Eigen::MatrixXd positions;
};

/// CGAL: set-up, then deform(iterations, 0) from the rest pose with the handles at their targets.
template <CGAL::Deformation_algorithm_tag Tag, class Solver>
Timing run_cgal(const sqe::Mesh& mesh, const Handles& h, int iterations) {
  CgalMesh cgal = to_cgal(mesh);
  Timing out;
  const auto t0 = Clock::now();
  using Deformation = CGAL::Surface_mesh_deformation<CgalMesh, CGAL::Default, CGAL::Default, Tag, CGAL::Default, Solver>;
  Deformation deformation(cgal);
  deformation.insert_roi_vertices(cgal.vertices().begin(), cgal.vertices().end());
  for (size_t k = 0; k < h.vertices.size(); ++k) {
    const CgalVertex v(static_cast<CgalMesh::size_type>(h.vertices[k]));
    deformation.insert_control_vertex(v);
  }
  for (size_t k = 0; k < h.vertices.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    deformation.set_target_position(CgalVertex(static_cast<CgalMesh::size_type>(h.vertices[k])),
                                    Kernel::Point_3(h.positions(r, 0), h.positions(r, 1), h.positions(r, 2)));
  }
  if (!deformation.preprocess()) {
    std::fprintf(stderr, "CGAL preprocess failed\n");
    std::exit(1);
  }
  out.setup = sqe::seconds_since(t0);
  const auto t1 = Clock::now();
  deformation.deform(static_cast<unsigned>(iterations), 0.0);
  out.per_iteration = sqe::seconds_since(t1) / iterations;
  out.positions = positions_of(cgal);
  return out;
}

struct SqeMethod {
  bool spokes;
  double beta;
  std::string solver;
  int threads;                     // 0: all
  bool per_triangle_fit = false;   // arap-spokes without its target cache (each rotation fitted 6 times)
  bool evaluate_every_iteration = true;  // false: start and end only, as CGAL's deform(N, 0)
};

/// `energy` without its target cache (every vertex rotation fitted per incident triangle), for
/// the rows that show what the cache saves.
class WithoutTargetCache final : public sqe::Energy {
 public:
  explicit WithoutTargetCache(const sqe::Energy& energy) : energy_(energy) {}
  const sqe::Mesh& mesh() const override { return energy_.mesh(); }
  int components() const override { return energy_.components(); }
  int coordinates() const override { return energy_.coordinates(); }
  sqe::EnergyForm form() const override { return energy_.form(); }
  sqe::Discretization discretization() const override { return energy_.discretization(); }
  void stencil(sqe::Index site, sqe::Stencil& vertices) const override { energy_.stencil(site, vertices); }
  void local_operator(sqe::Index t, sqe::LocalMatrix& op) const override { energy_.local_operator(t, op); }
  void local_target(sqe::Index t, const Eigen::MatrixXd& state, sqe::LocalMatrix& target) const override {
    energy_.local_target(t, state, target);
  }
  int constrained_vertices_needed() const override { return energy_.constrained_vertices_needed(); }

 private:
  const sqe::Energy& energy_;
};

Timing run_sqe(const sqe::Mesh& mesh, const Handles& h, const SqeMethod& m, int iterations) {
  const sqe::ThreadLimit limit(m.threads);
  Timing out;
  const auto t0 = Clock::now();
  std::unique_ptr<sqe::Energy> energy;
  if (m.spokes) energy = std::make_unique<sqe::SpokesAndRimsArapEnergy>(mesh);
  else energy = std::make_unique<sqe::SurfaceArapEnergy>(mesh);
  std::unique_ptr<sqe::Energy> uncached;
  if (m.per_triangle_fit) uncached = std::make_unique<WithoutTargetCache>(*energy);
  sqe::SmoothingNormOptions norm_options;
  norm_options.beta = m.beta;
  norm_options.scale_invariant = true;
  const sqe::SmoothingNorm norm(mesh, norm_options);
  const sqe::EnergyMinimizer minimizer(uncached ? *uncached : *energy, norm, sqe::VertexConstraints::hard(h.vertices),
                                       sqe::parse_solver_config(m.solver));
  out.setup = sqe::seconds_since(t0);
  // CGAL's first iteration: rotations I, then the global step with the handles at their targets.
  // From the rest pose sqe's first local step fits R_i = I (to rounding): the same iteration.
  const Eigen::MatrixXd& start = mesh.vertices;
  sqe::LocalGlobalOptions fixed;
  fixed.iterations = iterations;
  fixed.evaluate_every_iteration = m.evaluate_every_iteration;
  const auto t1 = Clock::now();
  const sqe::LocalGlobalResult r = sqe::minimize_local_global(minimizer, start, h.positions, {}, fixed);
  out.per_iteration = sqe::seconds_since(t1) / iterations;
  if (!r.result.status.success) {
    std::fprintf(stderr, "sqe: %s\n", r.result.status.message.c_str());
    std::exit(1);
  }
  out.local = r.result.times.assembly / iterations;
  out.solve = r.result.times.solve / iterations;
  out.positions = r.result.positions;
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Where sqe's global step goes (arap-spokes, cholmod, the state after one iteration): median
/// ms of W_n c, of E^T (W_n c), and of the whole global step (solve_with_targets without
/// energies: right-hand side, handle elimination, back-substitution, positions).
void global_step_breakdown(const sqe::Mesh& mesh, const Handles& h, double beta, int repeats) {
  const sqe::SpokesAndRimsArapEnergy energy(mesh);
  sqe::SmoothingNormOptions norm_options;
  norm_options.beta = beta;
  norm_options.scale_invariant = true;
  const sqe::SmoothingNorm norm(mesh, norm_options);
  const sqe::EnergyMinimizer minimizer(energy, norm, sqe::VertexConstraints::hard(h.vertices),
                                       sqe::parse_solver_config("cholmod"));
  Eigen::MatrixXd state = mesh.vertices;
  for (size_t k = 0; k < h.vertices.size(); ++k) state.row(h.vertices[k]) = h.positions.row(static_cast<Eigen::Index>(k));
  const Eigen::MatrixXd c = minimizer.targets(state);
  std::vector<double> weighted, product, whole, local, substitution;
  minimizer.prepare_repeated_solves();  // as minimize_local_global does
  const sqe::LinearSolver& solver = minimizer.problem().solver();
  const Eigen::MatrixXd free_rhs = Eigen::MatrixXd::Ones(solver.size(), 3);
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    const Eigen::MatrixXd wc = norm.apply(c);
    weighted.push_back(1e3 * sqe::seconds_since(t0));
    t0 = Clock::now();
    const Eigen::MatrixXd rhs = minimizer.energy_operator().transpose() * wc;
    product.push_back(1e3 * sqe::seconds_since(t0));
    t0 = Clock::now();
    const sqe::MinimizerResult step = minimizer.solve_with_targets(c, h.positions, {}, false, state);
    whole.push_back(1e3 * sqe::seconds_since(t0));
    t0 = Clock::now();
    const Eigen::MatrixXd next = minimizer.targets(step.positions);
    local.push_back(1e3 * sqe::seconds_since(t0));
    t0 = Clock::now();
    Eigen::MatrixXd free_solution;
    if (!solver.solve(free_rhs, free_solution).success) std::exit(1);
    substitution.push_back(1e3 * sqe::seconds_since(t0));
    if (rhs.rows() == 0 || next.rows() == 0) std::exit(1);  // keep the products
  }
  std::printf("| %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", beta, median(local), median(weighted), median(product),
              median(substitution), median(whole));
}

/// E_SR of positions (|V| x 3) with the rotations they induce: 3 E_P + rotation spread (beta 0).
double spokes_and_rims_energy(const sqe::Mesh& mesh, const Eigen::MatrixXd& positions) {
  const sqe::SpokesAndRimsArapEnergy energy(mesh);
  const sqe::SmoothingNorm norm(mesh, sqe::SmoothingNormOptions{});
  const sqe::MinimizerResult r = sqe::evaluate_energy(energy, norm, positions, positions);
  return 3.0 * r.integral_energy + energy.rotation_spread(energy.vertex_rotations(positions));
}

sqe::Mesh load(const std::string& spec) {
  if (spec.rfind("torus:", 0) == 0) {
    int nu = 400, nv = 400;
    std::sscanf(spec.c_str(), "torus:%d:%d", &nu, &nv);
    return sqe::torus(nu, nv);
  }
  sqe::Mesh mesh = sqe::read_mesh(spec).mesh;
  sqe::validate_mesh(mesh, spec);
  return mesh;
}

}  // namespace

int main(int argc, char** argv) {
  const char* data = std::getenv("SQE_DATA_DIR");
  const std::string spec =
      argc > 1 ? argv[1] : std::string(data ? data : "../shared/data") + "/public/closed_spot_23k.obj";
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 5;
  const int iterations = argc > 3 ? std::atoi(argv[3]) : 10;
  const int agree = argc > 4 ? std::atoi(argv[4]) : 200;
  const sqe::Mesh mesh = load(spec);
  const Handles h = bottom_fixed_top_moved(mesh);
  std::printf("%s: %ld vertices, %ld triangles, %zu + %zu hard handles, %d rounds of %d iterations, %d threads\n\n",
              spec.c_str(), static_cast<long>(mesh.vertex_count()), static_cast<long>(mesh.element_count()),
              h.vertices.size() / 2, h.vertices.size() / 2, rounds, iterations, sqe::active_thread_count());

  struct Method {
    std::string name;
    std::function<Timing()> run;
    bool cgal;
  };
  std::vector<Method> methods;
  using FreeCholmod = FreeBlockCholmodTraits;
  methods.push_back({"CGAL SPOKES_AND_RIMS SparseLU", [&] { return run_cgal<CGAL::SPOKES_AND_RIMS, DefaultSolver>(mesh, h, iterations); }, true});
  methods.push_back({"CGAL SPOKES_AND_RIMS CHOLMOD", [&] { return run_cgal<CGAL::SPOKES_AND_RIMS, FreeCholmod>(mesh, h, iterations); }, true});
  methods.push_back({"CGAL ORIGINAL_ARAP SparseLU", [&] { return run_cgal<CGAL::ORIGINAL_ARAP, DefaultSolver>(mesh, h, iterations); }, true});
  methods.push_back({"CGAL ORIGINAL_ARAP CHOLMOD", [&] { return run_cgal<CGAL::ORIGINAL_ARAP, FreeCholmod>(mesh, h, iterations); }, true});
  const std::vector<SqeMethod> sqe_methods = {
      {true, 0.0, "cholmod", 0}, {true, 0.0, "ldlt", 0},  {true, 0.2, "cholmod", 0},  {true, 0.2, "ldlt", 0},
      {false, 0.0, "cholmod", 0}, {false, 0.0, "ldlt", 0}, {false, 0.2, "cholmod", 0}, {false, 0.2, "ldlt", 0},
      {true, 0.0, "cholmod", 1},  {true, 0.0, "cholmod", 0, true}, {true, 0.0, "cholmod", 0, false, false},
      {true, 0.2, "cholmod", 0, false, false}};
  for (const SqeMethod& m : sqe_methods) {
    char name[96];
    std::snprintf(name, sizeof name, "sqe %s beta %.1f %s%s%s%s", m.spokes ? "arap-spokes" : "arap", m.beta, m.solver.c_str(),
                  m.threads == 1 ? " 1 thread" : "", m.per_triangle_fit ? " without target cache" : "",
                  m.evaluate_every_iteration ? "" : " end states evaluated");
    methods.push_back({name, [&, m] { return run_sqe(mesh, h, m, iterations); }, false});
  }
  // Interleaved rounds; the first CGAL method is the reference of the ratios.
  std::vector<std::vector<Timing>> times(methods.size());
  for (int r = 0; r < rounds; ++r)
    for (size_t k = 0; k < methods.size(); ++k) {
      const size_t m = (k + static_cast<size_t>(r)) % methods.size();
      times[m].push_back(methods[m].run());
      std::fprintf(stderr, "round %d %-40s setup %.3f s, %.2f ms / iteration\n", r, methods[m].name.c_str(),
                   times[m].back().setup, 1e3 * times[m].back().per_iteration);
    }
  if (rounds > 0) std::printf("| method | set-up (s) | ms / iteration | local ms | global ms | rest ms | iteration / CGAL S&R SparseLU | "
              "set-up / CGAL S&R SparseLU | iteration / CGAL S&R CHOLMOD |\n|---|---|---|---|---|---|---|---|---|\n");
  for (size_t m = 0; rounds > 0 && m < methods.size(); ++m) {
    std::vector<double> setup, iteration, local, global, rest, ratio_it, ratio_setup, ratio_cholmod;
    for (int r = 0; r < rounds; ++r) {
      const Timing& t = times[m][static_cast<size_t>(r)];
      setup.push_back(t.setup);
      iteration.push_back(1e3 * t.per_iteration);
      local.push_back(1e3 * t.local);
      global.push_back(1e3 * t.solve);
      rest.push_back(1e3 * (t.per_iteration - t.local - t.solve));
      ratio_it.push_back(t.per_iteration / times[0][static_cast<size_t>(r)].per_iteration);
      ratio_setup.push_back(t.setup / times[0][static_cast<size_t>(r)].setup);
      ratio_cholmod.push_back(t.per_iteration / times[1][static_cast<size_t>(r)].per_iteration);
    }
    char local_text[32] = "-", global_text[32] = "-", rest_text[32] = "-";
    if (!methods[m].cgal) {
      std::snprintf(local_text, sizeof local_text, "%.1f", median(local));
      std::snprintf(global_text, sizeof global_text, "%.1f", median(global));
      std::snprintf(rest_text, sizeof rest_text, "%.1f", median(rest));
    }
    std::printf("| %s | %.3f | %.1f | %s | %s | %s | %.2f | %.2f | %.2f |\n", methods[m].name.c_str(), median(setup),
                median(iteration), local_text, global_text, rest_text, median(ratio_it), median(ratio_setup), median(ratio_cholmod));
  }
  std::fflush(stdout);

  const int repeats = std::max(3, 2 * rounds + 1);
  std::printf("\nsqe arap-spokes, cholmod, all threads: one local step and the parts of one global step (median ms of %d)\n\n"
              "| beta | local step | W_n c | E^T (W_n c) | back-substitution (solver alone) | global step |\n|---|---|---|---|---|---|\n", repeats);
  for (const double beta : {0.0, 0.2}) global_step_breakdown(mesh, h, beta, repeats);
  std::fflush(stdout);

  if (agree > 0) {
    // Same energy, same start (rest pose, R = I), same steps: the two sequences agree up to
    // rounding and the solvers' accuracy, whether or not they have converged.
    const Timing cgal = run_cgal<CGAL::SPOKES_AND_RIMS, FreeCholmod>(mesh, h, agree);
    const Timing ours = run_sqe(mesh, h, {true, 0.0, "cholmod", 0}, agree);
    const Timing cgal_more = run_cgal<CGAL::SPOKES_AND_RIMS, FreeCholmod>(mesh, h, 2 * agree);
    const Timing ours_more = run_sqe(mesh, h, {true, 0.0, "cholmod", 0}, 2 * agree);
    Eigen::Vector3d extent = mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff();
    const double diagonal = extent.norm();
    auto distance = [&](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
      return (a - b).rowwise().norm().maxCoeff() / diagonal;
    };
    std::printf("\n| iterations | E_SR CGAL | E_SR sqe | max distance / diagonal | CGAL moved since N | sqe moved since N |\n"
                "|---|---|---|---|---|---|\n");
    std::printf("| %d | %.8g | %.8g | %.3g | | |\n", agree, spokes_and_rims_energy(mesh, cgal.positions),
                spokes_and_rims_energy(mesh, ours.positions), distance(cgal.positions, ours.positions));
    std::printf("| %d | %.8g | %.8g | %.3g | %.3g | %.3g |\n", 2 * agree, spokes_and_rims_energy(mesh, cgal_more.positions),
                spokes_and_rims_energy(mesh, ours_more.positions), distance(cgal_more.positions, ours_more.positions),
                distance(cgal_more.positions, cgal.positions), distance(ours_more.positions, ours.positions));
  }
  return 0;
}
