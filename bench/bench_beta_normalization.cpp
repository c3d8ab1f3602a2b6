// Does beta mean the same on every tessellation? Planar ASAP and ARAP (14 steps from ASAP, as
// Fig. 7) with the three normalisations of B (BetaNormalization: paper, scale, gradient) on
//   bar    Fig. 7's 8 x 1 domain: regular (48 x 6 cells), irregular (36 x 5, jittered 0.3 cells)
//          and graded (34 x 6, columns growing by 1.12), each at refinement levels 0, 1, 2 (cells
//          halved per level; the graded ratio is its square root per level, so the columns of
//          level k are among those of level k+1), the same four corner handles;
//   woody  $SQE_DATA_DIR/public/planar_woody.obj (or the mesh given) refined 0, 1, 2 times by
//          1-to-4 subdivision ("subdivided") and the same with every interior vertex jittered by
//          up to 0.3 of its shortest edge ("jittered") and with the lower 60 % and 30 % of the
//          height refined once and twice more (red-green, "graded"); the vertices in the lowest 8 %
//          of the height fixed, those in the highest 8 % moved sideways by 0.25 of the height.
// Results are compared at common points of the shape (bar: Fig. 7's 123 points; woody: the
// centroids of the unrefined triangles), by barycentric interpolation in the triangle containing
// the point; distances are means over the points, in 1e-4 of the bounding-box diagonal.
// Columns:
//   effect      distance between the beta and the beta = 0 result on the first tessellation, level 0
//   tess L0/L2  distance between the first tessellation and each other one at level 0 / level 2
//   refine      distance between level 0 and level 2 of each tessellation
//   E_R/E_P     of the first and the last tessellation at level 0 and of the first at level 2
// Rows "x@b" use the normalisation x at the beta whose beta/(1-beta) sum(B_x) equals
// b/(1-b) sum(B_paper) on the first tessellation at level 0 (the same total regularisation there).
//   sqe_bench_beta_normalization [MESH]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "sqe/apps/planar_deformation.h"
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/mesh_refinement.h"
#include "sqe/mesh_validation.h"
#include "sqe/smoothing_norm.h"

namespace {

using namespace sqe;

/// Where sample points lie in a rest mesh: triangle and barycentric weights, so that the image of
/// a point under a deformation is the same combination of the deformed corners.
struct Samples {
  std::vector<Eigen::Vector3i> corners;
  std::vector<Eigen::Vector3d> weights;

  Eigen::MatrixXd image(const Eigen::MatrixXd& positions) const {
    Eigen::MatrixXd out(static_cast<Index>(corners.size()), 2);
    for (size_t s = 0; s < corners.size(); ++s) {
      Eigen::RowVector2d p = Eigen::RowVector2d::Zero();
      for (int k = 0; k < 3; ++k) p += weights[s](k) * positions.row(corners[s](k));
      out.row(static_cast<Index>(s)) = p;
    }
    return out;
  }
};

/// Locates every point in `mesh` through a uniform grid of buckets of triangle bounding boxes.
/// Throws InvalidArgument for a point outside every triangle.
Samples locate(const Mesh& mesh, const std::vector<Eigen::Vector2d>& points) {
  const Eigen::Vector2d lo = mesh.vertices.colwise().minCoeff().transpose(), hi = mesh.vertices.colwise().maxCoeff().transpose();
  const int n = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(mesh.element_count()))));
  const Eigen::Vector2d cell = (hi - lo) / n;
  auto bucket = [&](const Eigen::Vector2d& p, int a) {
    return std::clamp(static_cast<int>((p(a) - lo(a)) / cell(a)), 0, n - 1);
  };
  std::vector<std::vector<Index>> buckets(static_cast<size_t>(n) * n);
  for (Index t = 0; t < mesh.element_count(); ++t) {
    Eigen::Vector2d tlo = mesh.vertices.row(mesh.elements(t, 0)).transpose(), thi = tlo;
    for (int k = 1; k < 3; ++k) {
      tlo = tlo.cwiseMin(mesh.vertices.row(mesh.elements(t, k)).transpose());
      thi = thi.cwiseMax(mesh.vertices.row(mesh.elements(t, k)).transpose());
    }
    for (int i = bucket(tlo, 0); i <= bucket(thi, 0); ++i)
      for (int j = bucket(tlo, 1); j <= bucket(thi, 1); ++j) buckets[static_cast<size_t>(j) * n + i].push_back(t);
  }
  Samples out;
  for (const Eigen::Vector2d& p : points) {
    bool found = false;
    for (Index t : buckets[static_cast<size_t>(bucket(p, 1)) * n + bucket(p, 0)]) {
      const Eigen::Vector2d a = mesh.vertices.row(mesh.elements(t, 0)), b = mesh.vertices.row(mesh.elements(t, 1)),
                            c = mesh.vertices.row(mesh.elements(t, 2));
      const double area = signed_area(a, b, c);
      const double la = signed_area(p, b, c) / area, lb = signed_area(a, p, c) / area, lc = 1.0 - la - lb;
      if (la >= -1e-12 && lb >= -1e-12 && lc >= -1e-12) {
        out.corners.emplace_back(mesh.elements(t, 0), mesh.elements(t, 1), mesh.elements(t, 2));
        out.weights.emplace_back(la, lb, lc);
        found = true;
        break;
      }
    }
    if (!found) throw InvalidArgument("sample point outside the mesh");
  }
  return out;
}

Index nearest_vertex(const Mesh& mesh, const Eigen::Vector2d& p) {
  Index best = 0;
  for (Index v = 1; v < mesh.vertex_count(); ++v)
    if ((mesh.vertices.row(v).transpose() - p).norm() < (mesh.vertices.row(best).transpose() - p).norm()) best = v;
  return best;
}

/// One shape: tessellations x levels of rest meshes, their handles, the common sample points.
struct Study {
  std::string name;
  std::vector<std::string> tessellations;
  std::vector<std::vector<Mesh>> meshes;  // [tessellation][level]
  std::vector<std::vector<HandleSet>> handles;
  std::vector<std::vector<Samples>> samples;
  double diagonal = 1.0;
};

constexpr int kLevels = 3;

Study bar_study() {
  constexpr double kLength = 8.0, kWidth = 1.0;
  Study study;
  study.name = "bar";
  study.tessellations = {"regular", "irregular", "graded"};
  study.meshes.resize(3);
  for (int level = 0; level < kLevels; ++level) {
    const int f = 1 << level;
    study.meshes[0].push_back(planar_grid(48 * f, 6 * f, kLength, kWidth));
    study.meshes[1].push_back(jittered_planar_grid(36 * f, 5 * f, kLength, kWidth, 0.3, 7));
    study.meshes[2].push_back(graded_planar_grid(34 * f, 6 * f, kLength, kWidth, std::pow(1.12, 1.0 / f)));
  }
  std::vector<Eigen::Vector2d> points;
  for (double y : {0.1, 0.5, 0.9})
    for (int i = 0; i <= 40; ++i) points.emplace_back(0.05 + (kLength - 0.1) * i / 40.0, y);
  const Eigen::Vector2d corners[4] = {{0, 0}, {0, kWidth}, {kLength, 0}, {kLength, kWidth}};
  Eigen::MatrixXd targets(4, 2);
  targets << 0, 0, 0, kWidth, 6.0, 3.2, 5.0, 3.6;
  study.handles.resize(3);
  study.samples.resize(3);
  for (int k = 0; k < 3; ++k)
    for (const Mesh& mesh : study.meshes[k]) {
      HandleSet h;
      for (const auto& c : corners) h.vertices.push_back(nearest_vertex(mesh, c));
      h.positions = targets;
      study.handles[k].push_back(h);
      study.samples[k].push_back(locate(mesh, points));
    }
  study.diagonal = std::hypot(kLength, kWidth);
  return study;
}

Study mesh_study(const std::string& path) {
  Study study;
  const Mesh base = to_planar(read_mesh(path).mesh);
  validate_mesh(base, path);
  study.name = path.substr(path.find_last_of('/') + 1);
  study.tessellations = {"subdivided", "jittered", "graded"};
  study.meshes.resize(3);
  const Eigen::Vector2d lo = base.vertices.colwise().minCoeff().transpose(), hi = base.vertices.colwise().maxCoeff().transpose();
  Mesh level = base;
  for (int k = 0; k < kLevels; ++k) {
    if (k > 0) level = subdivide_triangles(level);
    study.meshes[0].push_back(level);
    study.meshes[1].push_back(jitter_interior_vertices(level, 0.3, 11 + k));
    // Graded: the lower 60 % refined once more, the lower 30 % twice (red-green, so thin
    // triangles at the borders of the refined bands).
    Mesh graded = level;
    for (double fraction : {0.6, 0.3}) {
      std::vector<bool> marked(graded.element_count());
      for (Index t = 0; t < graded.element_count(); ++t) {
        double y = 0;
        for (int c = 0; c < 3; ++c) y += graded.vertices(graded.elements(t, c), 1) / 3.0;
        marked[t] = y < lo(1) + fraction * (hi(1) - lo(1));
      }
      graded = refine_triangles(graded, marked);
    }
    study.meshes[2].push_back(graded);
  }
  // Region handles (point handles would make the result depend on the resolution near each
  // handle, whatever beta): the vertices in the lowest 8 % of the height fixed, those in the
  // highest 8 % moved sideways by 0.25 of the height.
  const double height = hi(1) - lo(1);
  auto region_handles = [&](const Mesh& mesh) {
    HandleSet h;
    std::vector<Eigen::RowVector2d> targets;
    for (Index v = 0; v < mesh.vertex_count(); ++v) {
      const double y = mesh.vertices(v, 1);
      if (y < lo(1) + 0.08 * height || y > hi(1) - 0.08 * height) {
        h.vertices.push_back(v);
        targets.push_back(mesh.vertices.row(v) + Eigen::RowVector2d(y > hi(1) - 0.08 * height ? 0.25 * height : 0.0, 0.0));
      }
    }
    h.positions.resize(static_cast<Index>(targets.size()), 2);
    for (size_t i = 0; i < targets.size(); ++i) h.positions.row(static_cast<Index>(i)) = targets[i];
    return h;
  };
  std::vector<Eigen::Vector2d> points;
  for (Index t = 0; t < base.element_count(); ++t)
    points.emplace_back((base.vertices.row(base.elements(t, 0)) + base.vertices.row(base.elements(t, 1)) +
                         base.vertices.row(base.elements(t, 2))).transpose() / 3.0);
  study.handles.resize(3);
  study.samples.resize(3);
  for (int k = 0; k < 3; ++k)
    for (const Mesh& mesh : study.meshes[k]) {
      study.handles[k].push_back(region_handles(mesh));
      validate_mesh(mesh, study.name + " " + study.tessellations[k]);
      study.samples[k].push_back(locate(mesh, points));
    }
  study.diagonal = bounding_box_diagonal(base.vertices);
  return study;
}

struct Run {
  Eigen::MatrixXd image;  // at the samples
  double ratio = 0;       // E_R / E_P
};

Run run(const Study& study, int tessellation, int level, const std::string& energy, BetaNormalization normalization, double beta) {
  PlanarDeformOptions options;
  options.energy = energy;
  options.norm.beta = beta;
  options.norm.normalization = normalization;
  options.iteration.iterations = 14;
  const PlanarDeformResult r = deform_planar(study.meshes[tessellation][level], study.handles[tessellation][level], options);
  Run out;
  out.image = study.samples[tessellation][level].image(r.result.positions);
  out.ratio = r.result.variation_energy / r.result.integral_energy;
  return out;
}

double mean_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double diagonal) {
  return 1e4 * (a - b).rowwise().norm().mean() / diagonal;
}

/// The beta of `normalization` whose beta/(1-beta) sum(B) equals b/(1-b) sum(B_paper) on `mesh`.
double matched_beta(const Mesh& mesh, BetaNormalization normalization, double b) {
  SmoothingNormOptions paper, other;
  paper.beta = other.beta = 0.5;
  other.normalization = normalization;
  const double ratio = SmoothingNorm(mesh, paper).facet_weights().sum() / SmoothingNorm(mesh, other).facet_weights().sum();
  const double odds = b / (1.0 - b) * ratio;
  return odds / (1.0 + odds);
}

void print_study(const Study& study, const std::string& energy) {
  const int tess = static_cast<int>(study.tessellations.size());
  std::printf("\n### %s, %s\n\n", study.name.c_str(), energy.c_str());
  for (int k = 0; k < tess; ++k) {
    const Eigen::VectorXd area = element_measures(study.meshes[k][0]);
    std::printf("%s: %d / %d / %d triangles, level-0 area max/min %.1f\n", study.tessellations[k].c_str(),
                static_cast<int>(study.meshes[k][0].element_count()), static_cast<int>(study.meshes[k][1].element_count()),
                static_cast<int>(study.meshes[k][2].element_count()), area.maxCoeff() / area.minCoeff());
  }
  std::printf("\n| normalisation | beta | effect |");
  for (int level : {0, 2})
    for (int k = 1; k < tess; ++k) std::printf(" tess L%d %s |", level, study.tessellations[k].substr(0, 5).c_str());
  for (int k = 0; k < tess; ++k) std::printf(" refine %s |", study.tessellations[k].substr(0, 5).c_str());
  std::printf(" E_R/E_P %s L0 | E_R/E_P %s L0 | E_R/E_P %s L2 |\n|---|---|---|", study.tessellations[0].substr(0, 5).c_str(),
              study.tessellations[tess - 1].substr(0, 5).c_str(), study.tessellations[0].substr(0, 5).c_str());
  for (int c = 0; c < 2 * (tess - 1) + tess + 3; ++c) std::printf("---|");
  std::printf("\n");
  const Eigen::MatrixXd unregularised = run(study, 0, 0, energy, BetaNormalization::paper, 0.0).image;
  struct Row {
    BetaNormalization normalization;
    double beta;
    std::string label;
  };
  std::vector<Row> rows = {{BetaNormalization::paper, 0.0, "(any)"}};
  for (BetaNormalization n : {BetaNormalization::paper, BetaNormalization::scale, BetaNormalization::gradient})
    for (double b : {0.2, 0.4}) {
      rows.push_back({n, b, to_string(n)});
      if (n != BetaNormalization::paper) {
        char label[64];
        std::snprintf(label, sizeof label, "%s@%.1f", to_string(n).c_str(), b);
        rows.push_back({n, matched_beta(study.meshes[0][0], n, b), label});
      }
    }
  for (const Row& row : rows) {
    std::vector<std::vector<Run>> runs(tess);
    for (int k = 0; k < tess; ++k)
      for (int level = 0; level < kLevels; ++level)
        runs[k].push_back(run(study, k, level, energy, row.normalization, row.beta));
    std::printf("| %s | %.4g | %.2f |", row.label.c_str(), row.beta, mean_distance(runs[0][0].image, unregularised, study.diagonal));
    for (int level : {0, 2})
      for (int k = 1; k < tess; ++k) std::printf(" %.2f |", mean_distance(runs[0][level].image, runs[k][level].image, study.diagonal));
    for (int k = 0; k < tess; ++k) std::printf(" %.2f |", mean_distance(runs[k][0].image, runs[k][2].image, study.diagonal));
    std::printf(" %.4g | %.4g | %.4g |\n", runs[0][0].ratio, runs[tess - 1][0].ratio, runs[0][2].ratio);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string path;
    if (argc > 1) {
      path = argv[1];
    } else if (const char* data = std::getenv("SQE_DATA_DIR")) {
      path = std::string(data) + "/public/planar_woody.obj";
      if (!std::ifstream(path)) path.clear();
    }
    std::vector<Study> studies = {bar_study()};
    if (!path.empty()) studies.push_back(mesh_study(path));
    for (const Study& study : studies)
      for (const std::string energy : {"asap", "arap"}) print_study(study, energy);
    if (path.empty()) std::printf("\n(no real mesh: give one or set SQE_DATA_DIR)\n");
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
