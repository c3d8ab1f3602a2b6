// Does beta > 0 remove the creases that surface ARAP run to convergence makes on a closed mesh?
// Both surface ARAP forms (per-triangle rotations, sec. 5.3; spokes-and-rims, per-vertex
// rotations) for beta 0, 0.2, 0.4: flips (surface_flipped_triangles) after 50 steps and at
// convergence (tolerance 1e-8, at most 1000 steps), steps run, E, time per step. The bottom 10%
// of the vertices along the up axis are fixed, the top 10% rotated by 60 degrees about a horizontal
// axis through their centroid and moved sideways by 0.3 of the height (hard handles; angle and
// shift can be changed).
//   sqe_bench_surface_creases [MESH (default $SQE_DATA_DIR/public/closed_spot_23k.obj)] [UP AXIS 0|1|2 (1)]
//                             [ANGLE in degrees (60)] [SHIFT in heights (0.3)]
// Prints a Markdown table (docs/per-vertex.md).
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/energies/spokes_rims_arap.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/local_global.h"
#include "sqe/energy_minimizer.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"

namespace {

using namespace sqe;

struct Handles {
  HandleSet hard;
  Index fixed = 0, moved = 0;
};

Handles bottom_fixed_top_moved(const Mesh& mesh, int up, double degrees, double shift_heights) {
  const Index n = mesh.vertex_count();
  std::vector<Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return mesh.vertices(a, up) < mesh.vertices(b, up); });
  const Index tenth = n / 10;
  const double height = mesh.vertices.col(up).maxCoeff() - mesh.vertices.col(up).minCoeff();
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  for (Index k = n - tenth; k < n; ++k) centroid += mesh.vertices.row(order[static_cast<size_t>(k)]);
  centroid /= static_cast<double>(tenth);
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  axis((up + 1) % 3) = 1.0;  // horizontal
  const Eigen::Matrix3d R = Eigen::AngleAxisd(degrees * 3.14159265358979 / 180.0, axis).toRotationMatrix();
  Eigen::RowVector3d shift = Eigen::RowVector3d::Zero();
  shift((up + 2) % 3) = shift_heights * height;
  Handles h;
  h.hard.positions.resize(2 * tenth, 3);
  for (Index k = 0; k < tenth; ++k) {
    const Index v = order[static_cast<size_t>(k)];
    h.hard.vertices.push_back(v);
    h.hard.positions.row(k) = mesh.vertices.row(v);
  }
  for (Index k = 0; k < tenth; ++k) {
    const Index v = order[static_cast<size_t>(n - tenth + k)];
    h.hard.vertices.push_back(v);
    h.hard.positions.row(tenth + k) =
        (R * (mesh.vertices.row(v) - centroid).transpose()).transpose() + centroid + shift;
  }
  h.fixed = h.moved = tenth;
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  const char* data = std::getenv("SQE_DATA_DIR");
  std::string path = argc > 1 ? argv[1] : std::string(data ? data : "../shared/data") + "/public/closed_spot_23k.obj";
  const int up = argc > 2 ? std::atoi(argv[2]) : 1;
  const double degrees = argc > 3 ? std::atof(argv[3]) : 60.0, shift = argc > 4 ? std::atof(argv[4]) : 0.3;
  Mesh mesh = read_mesh(path).mesh;
  validate_mesh(mesh, path);
  const Handles handles = bottom_fixed_top_moved(mesh, up, degrees, shift);
  std::printf("%s: %ld vertices, %ld triangles, %ld fixed + %ld moved hard handles (%g degrees, shift %g heights), "
              "mean edge %.4g\n\n", path.c_str(), static_cast<long>(mesh.vertex_count()),
              static_cast<long>(mesh.element_count()), static_cast<long>(handles.fixed),
              static_cast<long>(handles.moved), degrees, shift, mean_edge_length(mesh));
  std::printf("| energy | beta | flips @50 | flips @conv | steps | converged | E_P | E_SR | ms / step |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string energy : {"arap", "arap-spokes"})
    for (const double beta : {0.0, 0.2, 0.4}) {
      // The start of deform_surface (rigid fit of the handles, handles set), then the iteration
      // with one factorisation, timed alone.
      SurfaceDeformOptions options;
      options.energy = energy;
      options.norm.beta = beta;
      options.norm.scale_invariant = true;
      options.iteration.iterations = 0;
      const Eigen::MatrixXd start = deform_surface(mesh, handles.hard, {}, options).result.positions;
      std::unique_ptr<Energy> form;
      if (energy == "arap") form = std::make_unique<SurfaceArapEnergy>(mesh);
      else form = std::make_unique<SpokesAndRimsArapEnergy>(mesh);
      SmoothingNormOptions norm_options;
      norm_options.beta = beta;
      norm_options.scale_invariant = true;
      const SmoothingNorm norm(mesh, norm_options);
      const EnergyMinimizer minimizer(*form, norm, VertexConstraints::of(handles.hard));
      LocalGlobalOptions fifty;
      fifty.iterations = 50;
      const LocalGlobalResult at50 = minimize_local_global(minimizer, start, handles.hard.positions, {}, fifty);
      LocalGlobalOptions converge;
      converge.tolerance = 1e-8;
      converge.max_iterations = 1000;
      const auto t0 = std::chrono::steady_clock::now();
      const LocalGlobalResult r = minimize_local_global(minimizer, start, handles.hard.positions, {}, converge);
      const double per_step = 1e3 * seconds_since(t0) / std::max(r.iterations, 1);
      std::string e_sr = "-";
      if (energy == "arap-spokes" && beta == 0.0) {
        const auto& spokes = static_cast<const SpokesAndRimsArapEnergy&>(*form);
        e_sr = std::to_string(3.0 * r.result.integral_energy +
                              spokes.rotation_spread(spokes.vertex_rotations(r.result.positions)));
      }
      std::printf("| %s | %.1f | %zu | %zu | %d | %s | %.6g | %s | %.1f |\n", energy.c_str(), beta,
                  surface_flipped_triangles(mesh, at50.result.positions).size(),
                  surface_flipped_triangles(mesh, r.result.positions).size(), r.iterations,
                  r.converged ? "yes" : "no", r.result.integral_energy, e_sr.c_str(), per_step);
      std::fflush(stdout);
    }
  return 0;
}
