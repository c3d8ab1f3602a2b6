// Fig. 7 of the paper: one domain, three tessellations (regular, irregular, strongly graded with
// long thin triangles), the same handles. Prints the tessellations' quality, the metrics of each
// result, and how far the results of two tessellations are apart (sampled at common points of the
// domain, relative to the domain's length) for each beta.
// Usage: example_fig7 [OUT_DIR]
#include <cmath>
#include <cstdio>

#include "example_scenes.h"
#include "sqe/backends.h"
#include "sqe/errors.h"

namespace {

using namespace sqe;

constexpr double kLength = 8.0, kWidth = 1.0;

Mesh regular() { return planar_grid(48, 6, kLength, kWidth); }

/// The generators are shared with bench_beta_normalization (sqe/mesh_generators.h).
Mesh irregular() { return jittered_planar_grid(36, 5, kLength, kWidth, 0.3, 7); }

/// Columns spaced geometrically (ratio 1.12): cells 0.014 wide at x = 0, 0.66 wide at x = 8.
Mesh graded() { return graded_planar_grid(34, 6, kLength, kWidth, 1.12); }

HandleSet corner_handles(const Mesh& m) {
  HandleSet h;
  const Eigen::Vector2d corners[4] = {{0, 0}, {0, kWidth}, {kLength, 0}, {kLength, kWidth}};
  const Eigen::Vector2d targets[4] = {{0, 0}, {0, kWidth}, {6.0, 3.2}, {5.0, 3.6}};
  for (int c = 0; c < 4; ++c) {
    Index best = 0;
    for (Index v = 0; v < m.vertex_count(); ++v)
      if ((m.vertices.row(v).transpose() - corners[c]).norm() < (m.vertices.row(best).transpose() - corners[c]).norm()) best = v;
    h.vertices.push_back(best);
  }
  h.positions.resize(4, 2);
  for (int c = 0; c < 4; ++c) h.positions.row(c) = targets[c].transpose();
  return h;
}

/// Deformed image of rest point p by barycentric interpolation in the triangle containing it.
Eigen::Vector2d image_of(const Mesh& rest, const Eigen::MatrixXd& deformed, const Eigen::Vector2d& p) {
  for (Index t = 0; t < rest.element_count(); ++t) {
    const Eigen::Vector2d a = rest.vertices.row(rest.elements(t, 0)), b = rest.vertices.row(rest.elements(t, 1)),
                          c = rest.vertices.row(rest.elements(t, 2));
    const double area = signed_area(a, b, c);
    const double la = signed_area(p, b, c) / area, lb = signed_area(a, p, c) / area, lc = 1.0 - la - lb;
    if (la >= -1e-12 && lb >= -1e-12 && lc >= -1e-12)
      return la * deformed.row(rest.elements(t, 0)).transpose() + lb * deformed.row(rest.elements(t, 1)).transpose() +
             lc * deformed.row(rest.elements(t, 2)).transpose();
  }
  throw InvalidArgument("sample point outside the domain");
}

void print_quality(const char* name, const Mesh& m) {
  const Eigen::VectorXd area = element_measures(m);
  double worst_ratio = 0.0;  // circumradius / inradius (2 for equilateral)
  for (Index t = 0; t < m.element_count(); ++t) {
    double l[3];
    for (int k = 0; k < 3; ++k) l[k] = (m.vertices.row(m.elements(t, k)) - m.vertices.row(m.elements(t, (k + 1) % 3))).norm();
    const double s = 0.5 * (l[0] + l[1] + l[2]);
    const double R = l[0] * l[1] * l[2] / (4 * area(t)), r = area(t) / s;
    worst_ratio = std::max(worst_ratio, R / r);
  }
  std::printf("%-10s %6d triangles, area max/min %8.1f (variation %7.0f %%), circumradius/inradius max %6.1f\n", name,
              m.element_count(), area.maxCoeff() / area.minCoeff(), 100.0 * (area.maxCoeff() / area.minCoeff() - 1.0),
              worst_ratio);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : ".";
  try {
    const Mesh meshes[3] = {regular(), irregular(), graded()};
    const char* names[3] = {"regular", "irregular", "graded"};
    for (int k = 0; k < 3; ++k) {
      validate_mesh(meshes[k], names[k]);
      print_quality(names[k], meshes[k]);
    }
    std::vector<Eigen::Vector2d> samples;
    for (double y : {0.1, 0.5, 0.9})
      for (int i = 0; i <= 40; ++i) samples.emplace_back(0.05 + (kLength - 0.1) * i / 40.0, y);
    for (const char* energy : {"asap", "arap"}) {
      std::printf("\n%s\n", energy);
      examples::print_header();
      for (double beta : {0.0, 0.2, 0.4}) {
        std::vector<RenderPanel> panels;
        std::vector<Eigen::MatrixXd> images;
        for (int k = 0; k < 3; ++k) {
          PlanarDeformOptions options;
          options.energy = energy;
          options.norm.beta = beta;
          options.iteration.iterations = 14;
          const HandleSet handles = corner_handles(meshes[k]);
          const PlanarDeformResult r = deform_planar(meshes[k], handles, options);
          examples::print_row(std::string(names[k]), beta, r);
          Eigen::MatrixXd image(samples.size(), 2);
          for (size_t s = 0; s < samples.size(); ++s) image.row(static_cast<Index>(s)) = image_of(meshes[k], r.result.positions, samples[s]);
          images.push_back(image);
          char title[64];
          std::snprintf(title, sizeof title, "%s, beta = %.1f", names[k], beta);
          panels.push_back(examples::panel_of(title, meshes[k], handles, r));
        }
        const double d01 = (images[0] - images[1]).rowwise().norm().maxCoeff() / kLength;
        const double d02 = (images[0] - images[2]).rowwise().norm().maxCoeff() / kLength;
        std::printf("  max distance between results / length: regular-irregular %.4f, regular-graded %.4f\n", d01, d02);
        char name[64];
        std::snprintf(name, sizeof name, "/fig7_%s_beta%.1f.png", energy, beta);
        RenderOptions render;
        render.panel_width = 360;
        render.panel_height = 300;
        render_panels(out + name, panels, render);
      }
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
