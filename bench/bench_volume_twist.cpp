// Volumetric ARAP on a bar twisted (by default) by 90 degrees about its long axis (one end
// fixed, the other end rotated and, with --squash F, pushed toward the fixed end by F lengths):
// beta 0, 0.2, 0.4 on a generated bar (12k tets; 98k with --large) and on
// tet_bar.mesh (8k tets) when its path is given. Prints the Markdown table of docs/volumes.md:
// inverted tets, max isometric distortion, E_P, E_R, iterations, time per iteration (wall time
// less that of the same run with no iteration, over the iterations; local step, global solve and
// the energy evaluation included), of which the local step and the global solve, factorisation.
//   sqe_bench_volume_twist [path/to/tet_bar.mesh] [--large] [--angle DEGREES (90)] [--squash F (0)]
#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;

/// Handles: the low end of `axis` fixed, the high end rotated by `angle` about the bar's long
/// axis through the centre of its cross-section.
sqe::HandleSet twisted_bar_handles(const sqe::Mesh& bar, int axis, double angle, double squash) {
  const Eigen::Vector3d lo = bar.vertices.colwise().minCoeff(), hi = bar.vertices.colwise().maxCoeff();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
  const double tolerance = 1e-4 * (hi - lo).norm();
  std::vector<sqe::Index> ends;
  std::vector<Eigen::Vector3d> targets;
  for (sqe::Index v = 0; v < bar.vertex_count(); ++v) {
    const Eigen::Vector3d p = bar.vertices.row(v).transpose();
    if (p(axis) < lo(axis) + tolerance) {
      ends.push_back(v);
      targets.push_back(p);
    } else if (p(axis) > hi(axis) - tolerance) {
      ends.push_back(v);
      targets.push_back(R * (p - centre) + centre - squash * (hi(axis) - lo(axis)) * Eigen::Vector3d::Unit(axis));
    }
  }
  sqe::HandleSet h;
  h.vertices = ends;
  h.positions.resize(static_cast<sqe::Index>(ends.size()), 3);
  for (size_t i = 0; i < ends.size(); ++i) h.positions.row(static_cast<sqe::Index>(i)) = targets[i].transpose();
  return h;
}

void run(const std::string& name, const sqe::Mesh& bar, int axis, double degrees, double squash) {
  const sqe::HandleSet handles = twisted_bar_handles(bar, axis, degrees * M_PI / 180.0, squash);
  for (double beta : {0.0, 0.2, 0.4}) {
    sqe::VolumeDeformOptions options;
    options.norm.beta = beta;
    options.iteration.tolerance = 1e-6;
    options.solver = sqe::parse_solver_config("cholmod");
    // The same run with no iteration: set-up (norm, assembly, factorisation), start and metrics.
    sqe::VolumeDeformOptions none = options;
    none.iteration.iterations = 0;
    auto t0 = Clock::now();
    const sqe::VolumeDeformResult r0 = sqe::deform_volume(bar, handles, {}, none);
    const double fixed_cost = std::chrono::duration<double>(Clock::now() - t0).count();
    t0 = Clock::now();
    const sqe::VolumeDeformResult r = sqe::deform_volume(bar, handles, {}, options);
    const double total = std::chrono::duration<double>(Clock::now() - t0).count();
    const int steps = std::max(1, r.iterations);
    std::printf("| %s | %lld | %.1f | %zu | %.4f | %.5g | %.5g | %d%s | %.1f | %.1f | %.1f | %.0f |\n", name.c_str(),
                static_cast<long long>(bar.element_count()), beta, r.quality.inverted.size(), r.quality.isometric.max,
                r.result.integral_energy, r.result.variation_energy, r.iterations, r.converged ? "" : " (cap)",
                1e3 * (total - fixed_cost) / steps, 1e3 * (r.times.assembly - r0.times.assembly) / steps,
                1e3 * r.times.solve / steps, 1e3 * r.times.factorization);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string bar_path;
  bool large = false;
  double degrees = 90.0, squash = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--large") large = true;
    else if (a == "--angle" && i + 1 < argc) degrees = std::stod(argv[++i]);
    else if (a == "--squash" && i + 1 < argc) squash = std::stod(argv[++i]);
    else bar_path = a;
  }
  std::printf("twist by %g degrees, squash %g\n\n", degrees, squash);
  std::printf("| mesh | tets | beta | inverted | max isometric | E_P | E_R | iterations | ms / iteration | local ms | "
              "global ms | factorisation ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  run("generated bar 4x1x1", sqe::tet_box(32, 8, 8, 4.0, 1.0, 1.0), 0, degrees, squash);
  if (!bar_path.empty()) run("tet_bar.mesh", sqe::read_mesh(bar_path).mesh, 2, degrees, squash);
  if (large) run("generated bar 4x1x1", sqe::tet_box(64, 16, 16, 4.0, 1.0, 1.0), 0, degrees, squash);
  return 0;
}
