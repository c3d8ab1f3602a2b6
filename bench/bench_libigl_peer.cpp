// Peer comparison with libigl, measured in one run: libigl is not a Debian package, so
// this target exists only when CMake is given a libigl checkout (-DSQE_LIBIGL_INCLUDE_DIR=
// <libigl>/include; header-only, Eigen is the only dependency it needs here). Same mesh, pins,
// handles, start and iteration count for both:
//   - LSCM end to end without I/O: igl::lscm against sqe::parametrize (method lscm: its checks,
//     the solve and the UV metrics) and against the solve alone (energy, E, W_n, problem, solve);
//   - ARAP parametrisation, time per iteration: igl::arap (dim 2: per-triangle rotations, Liu et
//     al.) against sqe's ArapParametrizationEnergy, one pin, both started from sqe's LSCM map;
//   - ARAP surface deformation, time per iteration: igl::arap (dim 3, spokes and rims, its
//     default) against sqe arap-spokes, and igl's per-triangle (ELEMENTS) against sqe arap.
//     Handles: the lowest and highest 5 % of the vertices along z, the highest moved by 0.1 of
//     the height along x.
// sqe: beta 0 and 0.2 (libigl has no beta: its one run is the yardstick of both; the goals are in
// docs/benchmarks.md), cholmod, all threads; its iteration also evaluates the energy of every state (the
// stopping rule), libigl's does not. libigl: its defaults (Eigen's SimplicialLLT, one thread).
// Set-up is excluded on both sides: arap_precomputation (libigl's right-hand-side operator K and
// its factorisation) and sqe's EnergyMinimizer with prepare_repeated_solves (the same two).
// Every round runs each pair in turn, the order swapped every round; ratios sqe / libigl are
// taken within a round and the table gives medians over the rounds.
//   sqe_bench_libigl_peer [rounds] [iterations] [MESH[:levels] ...]
// Without meshes: generated paraboloid caps of about 160k and 640k triangles.
#include <igl/arap.h>
#include <igl/lscm.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Eigen::VectorXi as_igl_indices(const std::vector<sqe::Index>& vertices) {
  Eigen::VectorXi b(static_cast<Eigen::Index>(vertices.size()));
  for (size_t k = 0; k < vertices.size(); ++k) b(static_cast<Eigen::Index>(k)) = static_cast<int>(vertices[k]);
  return b;
}

/// The lowest and highest 5 % of the vertices along z; the highest moved by 0.1 of the height along x.
sqe::HandleSet z_handles(const sqe::Mesh& mesh) {
  std::vector<std::pair<double, sqe::Index>> order;
  for (sqe::Index v = 0; v < mesh.vertex_count(); ++v) order.push_back({mesh.vertices(v, 2), v});
  std::sort(order.begin(), order.end());
  const size_t k = std::max<size_t>(1, order.size() / 20);
  const double height = order.back().first - order.front().first;
  sqe::HandleSet h;
  for (size_t i = 0; i < k; ++i) h.vertices.push_back(order[i].second);
  for (size_t i = order.size() - k; i < order.size(); ++i) h.vertices.push_back(order[i].second);
  h.positions.resize(static_cast<Eigen::Index>(h.vertices.size()), 3);
  for (size_t i = 0; i < h.vertices.size(); ++i) {
    h.positions.row(static_cast<Eigen::Index>(i)) = mesh.vertices.row(h.vertices[i]);
    if (i >= k) h.positions(static_cast<Eigen::Index>(i), 0) += 0.1 * height;
  }
  return h;
}

/// sqe: seconds per local/global iteration of `energy` (cholmod, `iterations` steps), set-up
/// (assembly, factorisation, prepare_repeated_solves) excluded.
double sqe_iteration(const sqe::Energy& energy, double beta, const sqe::HandleSet& handles, const Eigen::MatrixXd& start,
                     int iterations, Eigen::MatrixXd& result) {
  sqe::SmoothingNormOptions norm_options;
  norm_options.beta = beta;
  const sqe::SmoothingNorm norm(energy.mesh(), norm_options);
  const sqe::EnergyMinimizer minimizer(energy, norm, sqe::VertexConstraints::hard(handles.vertices),
                                       sqe::parse_solver_config("cholmod"));
  // Set-up, as arap_precomputation's K and factorisation on libigl's side: the right-hand-side
  // operator and the simplicial copy of the factor.
  minimizer.prepare_repeated_solves();
  sqe::LocalGlobalOptions fixed;
  fixed.iterations = iterations;
  const auto t = Clock::now();
  const sqe::LocalGlobalResult r = sqe::minimize_local_global(minimizer, start, handles.positions, {}, fixed);
  const double seconds = since(t) / iterations;
  if (!r.result.status.success) {
    std::fprintf(stderr, "sqe: %s\n", r.result.status.message.c_str());
    std::exit(1);
  }
  result = r.result.positions;
  return seconds;
}

/// libigl: seconds per iteration of igl::arap_solve (`iterations` steps), arap_precomputation excluded.
double igl_iteration(const sqe::Mesh& mesh, int dim, igl::ARAPEnergyType type, const sqe::HandleSet& handles,
                     const Eigen::MatrixXd& start, int iterations, Eigen::MatrixXd& result) {
  const Eigen::MatrixXi F = mesh.elements.cast<int>();
  const Eigen::VectorXi b = as_igl_indices(handles.vertices);
  igl::ARAPData data;
  data.energy = type;
  data.max_iter = iterations;
  if (!igl::arap_precomputation(mesh.vertices, F, dim, b, data)) {
    std::fprintf(stderr, "igl::arap_precomputation failed\n");
    std::exit(1);
  }
  result = start;
  const Eigen::MatrixXd bc = handles.positions.leftCols(dim);
  const auto t = Clock::now();
  igl::arap_solve(bc, data, result);
  return since(t) / iterations;
}

struct Row {
  std::string task;
  std::vector<double> sqe, igl, ratio;
  double apart = 0.0;  // largest distance between the results, relative to the result's size
};

void add(Row& row, double s, double l) {
  row.sqe.push_back(s);
  row.igl.push_back(l);
  row.ratio.push_back(s / l);
}

double relative_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double size = (a.colwise().maxCoeff() - a.colwise().minCoeff()).norm();
  return (a - b).rowwise().norm().maxCoeff() / size;
}

/// Runs first() and second() in that order on even rounds, the other way on odd ones.
void in_turn(int round, const std::function<void()>& first, const std::function<void()>& second) {
  if (round % 2 == 0) {
    first();
    second();
  } else {
    second();
    first();
  }
}

void measure(const std::string& name, const sqe::Mesh& surface, int rounds, int iterations) {
  const sqe::HandleSet pins = sqe::default_pins(surface);
  const Eigen::MatrixXi F = surface.elements.cast<int>();
  sqe::ParametrizeOptions lscm_options;
  lscm_options.method = sqe::ParametrizeMethod::lscm;
  const Eigen::MatrixXd uv_start = sqe::parametrize(surface, &pins, lscm_options).uv;  // also a warm-up

  Row lscm{"LSCM end to end (parametrize)"}, lscm_solve{"LSCM, the solve alone"};
  Row param{"ARAP parametrisation, per iteration"}, param_beta{"ARAP parametrisation, beta 0.2, per iteration"};
  Row spokes{"surface ARAP spokes and rims, per iteration"}, spokes_beta{"surface ARAP spokes and rims, beta 0.2, per iteration"};
  Row elements{"surface ARAP per triangle, per iteration"}, elements_beta{"surface ARAP per triangle, beta 0.2, per iteration"};
  const sqe::HandleSet one_pin{{pins.vertices[0]}, uv_start.row(pins.vertices[0])};
  const sqe::HandleSet handles = z_handles(surface);
  const sqe::ArapParametrizationEnergy param_energy(surface);
  const sqe::SpokesAndRimsArapEnergy spokes_energy(surface);
  const sqe::SurfaceArapEnergy elements_energy(surface);
  for (int r = 0; r < rounds; ++r) {
    double s = 0, l = 0, alone = 0;
    Eigen::MatrixXd ours, theirs;
    in_turn(
        r,
        [&] {
          auto t = Clock::now();
          ours = sqe::parametrize(surface, &pins, lscm_options).uv;
          s = since(t);
          t = Clock::now();
          const sqe::LscmEnergy energy(surface);
          const sqe::SmoothingNorm norm(surface);
          const sqe::EnergyMinimizer minimizer(energy, norm, sqe::VertexConstraints::hard(pins.vertices),
                                               sqe::parse_solver_config("cholmod"));
          const sqe::MinimizerResult solved = minimizer.solve(pins.positions);
          alone = since(t);
          if (!solved.status.success) std::exit(1);
        },
        [&] {
          const auto t = Clock::now();
          Eigen::SparseMatrix<double> Q;
          igl::lscm(surface.vertices, F, as_igl_indices(pins.vertices), pins.positions, theirs, Q);
          l = since(t);
        });
    add(lscm, s, l);
    add(lscm_solve, alone, l);
    lscm.apart = lscm_solve.apart = relative_distance(ours, theirs);
    // One libigl run against sqe at beta 0 (the same energy) and at beta 0.2 (the smoothed one).
    auto iteration_pair = [&](Row& row, Row& row_beta, const sqe::Energy& energy, const sqe::HandleSet& h,
                              const Eigen::MatrixXd& start, int dim, igl::ARAPEnergyType type) {
      double smoothed = 0;
      Eigen::MatrixXd unused;
      in_turn(
          r,
          [&] {
            s = sqe_iteration(energy, 0.0, h, start, iterations, ours);
            smoothed = sqe_iteration(energy, 0.2, h, start, iterations, unused);
          },
          [&] { l = igl_iteration(surface, dim, type, h, start, iterations, theirs); });
      add(row, s, l);
      add(row_beta, smoothed, l);
      row.apart = relative_distance(ours, theirs);
    };
    iteration_pair(param, param_beta, param_energy, one_pin, uv_start, 2, igl::ARAP_ENERGY_TYPE_DEFAULT);
    iteration_pair(spokes, spokes_beta, spokes_energy, handles, surface.vertices, 3, igl::ARAP_ENERGY_TYPE_SPOKES_AND_RIMS);
    iteration_pair(elements, elements_beta, elements_energy, handles, surface.vertices, 3, igl::ARAP_ENERGY_TYPE_ELEMENTS);
  }
  for (const Row* row : {&lscm, &lscm_solve, &param, &param_beta, &spokes, &spokes_beta, &elements, &elements_beta}) {
    char apart[32] = "";
    if (row->apart > 0.0) std::snprintf(apart, sizeof apart, "%.1e", row->apart);
    std::printf("| %s | %d | %s | %.4f | %.4f | **%.2f** | %s |\n", name.c_str(),
                static_cast<int>(surface.element_count()), row->task.c_str(), median(row->sqe), median(row->igl),
                median(row->ratio), apart);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const int iterations = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  std::printf("%d rounds, %d iterations per run, %d threads for sqe\n\n", rounds, iterations,
              sqe::active_thread_count());
  std::printf("| mesh | triangles | task | sqe (s) | libigl (s) | sqe / libigl | results apart |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|\n");
  if (argc <= 3) {
    for (int n : {283, 566}) measure("cap " + std::to_string(n), sqe::curved_patch(n, 0.3), rounds, iterations);
    return 0;
  }
  for (int a = 3; a < argc; ++a) {
    std::string path = argv[a];
    int levels = 0;
    if (const size_t colon = path.find_last_of(':'); colon != std::string::npos && colon + 1 < path.size() &&
                                                      path.find('/', colon) == std::string::npos) {
      levels = std::atoi(path.c_str() + colon + 1);
      path = path.substr(0, colon);
    }
    sqe::Mesh surface = sqe::read_mesh(path).mesh;
    for (int l = 0; l < levels; ++l) surface = sqe::subdivide_triangles(surface);
    std::string name = path.substr(path.find_last_of('/') + 1) + (levels ? " L" + std::to_string(levels) : "");
    measure(name, surface, rounds, iterations);
  }
  return 0;
}
