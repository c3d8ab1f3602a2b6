#include "sqe/mesh_validation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sqe/errors.h"

namespace sqe {

namespace {

/// element_quality from the element measures (element_measures(mesh)), in parallel over
/// elements: each value depends on its element only.   |T|
Eigen::VectorXd element_quality(const Mesh& mesh, const Eigen::VectorXd& measure) {
  const int k = mesh.simplex_size();
  Eigen::VectorXd quality(mesh.element_count());
  tbb::parallel_for(tbb::blocked_range<Index>(0, mesh.element_count(), 4096), [&](const tbb::blocked_range<Index>& range) {
    for (Index t = range.begin(); t != range.end(); ++t) {
      double squared = 0.0;
      for (int a = 0; a < k; ++a)
        for (int b = a + 1; b < k; ++b)
          squared += (mesh.vertices.row(mesh.elements(t, a)) - mesh.vertices.row(mesh.elements(t, b))).squaredNorm();
      if (squared == 0.0) {
        quality(t) = 0.0;
      } else if (k == 3) {
        quality(t) = 4.0 * std::sqrt(3.0) * measure(t) / squared;
      } else {
        const double rms = std::sqrt(squared / 6.0);
        quality(t) = 6.0 * std::sqrt(2.0) * measure(t) / (rms * rms * rms);
      }
    }
  });
  return quality;
}

}  // namespace

Eigen::VectorXd element_quality(const Mesh& mesh) { return element_quality(mesh, element_measures(mesh)); }

namespace {

QualitySummary summarize(const Eigen::VectorXd& quality, bool tetrahedral, double threshold) {
  QualitySummary summary;
  summary.threshold = threshold;
  summary.tetrahedral = tetrahedral;
  if (quality.size() == 0) return summary;
  summary.minimum = quality.minCoeff(&summary.worst);
  summary.mean = quality.mean();
  for (Index t = 0; t < quality.size(); ++t)
    if (quality(t) < threshold) {
      summary.below.push_back(t);
      summary.below_quality.push_back(quality(t));
    }
  return summary;
}

}  // namespace

QualitySummary summarize_quality(const Mesh& mesh, double threshold) {
  return summarize(element_quality(mesh), mesh.is_tetrahedral(), threshold);
}

std::string QualitySummary::describe_below() const {
  if (below.empty()) return "";
  std::ostringstream msg;
  const bool one = below.size() == 1;
  msg << below.size() << " " << (tetrahedral ? (one ? "tetrahedron is a sliver" : "tetrahedra are slivers")
                                             : (one ? "triangle is near-degenerate" : "triangles are near-degenerate"))
      << " (quality below " << threshold << "): ";
  constexpr size_t kListed = 10;
  for (size_t i = 0; i < below.size() && i < kListed; ++i)
    msg << (i ? ", " : "") << below[i] << " (" << below_quality[i] << ")";
  if (below.size() > kListed) msg << ", ...";
  msg << "; the worst is " << worst << " (" << minimum << ")";
  return msg.str();
}

void validate_mesh(const Mesh& mesh, const std::string& source, const ValidationOptions& options) {
  validated_interior_facets(mesh, source, options);
}

InteriorFacets validated_interior_facets(const Mesh& mesh, const std::string& source, const ValidationOptions& options) {
  auto fail = [&](const std::string& what) { throw MeshError(located(source, what)); };
  const int k = mesh.simplex_size();
  if (mesh.element_count() > 0 && k != 3 && k != 4) fail("elements must be triangles (3) or tetrahedra (4)");
  if (mesh.dimension() != 2 && mesh.dimension() != 3) fail("vertices must have 2 or 3 coordinates");
  if (k == 4 && mesh.dimension() != 3) fail("tetrahedra need 3D vertices");
  for (Index v = 0; v < mesh.vertex_count(); ++v)
    if (!mesh.vertices.row(v).allFinite()) fail("vertex " + std::to_string(v) + " has a non-finite coordinate");
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int a = 0; a < k; ++a) {
      const Index v = mesh.elements(t, a);
      if (v < 0 || v >= mesh.vertex_count())
        fail("element " + std::to_string(t) + " has vertex index " + std::to_string(v) + " out of range [0, " +
             std::to_string(mesh.vertex_count()) + ")");
      for (int b = 0; b < a; ++b)
        if (mesh.elements(t, b) == v) fail("element " + std::to_string(t) + " repeats vertex " + std::to_string(v));
    }
  if (mesh.element_count() == 0) fail("mesh has no elements");

  const double diag = bounding_box_diagonal(mesh.vertices);
  const double scale = std::pow(diag, k == 3 ? 2 : 3);
  if (!std::isfinite(scale)) {
    std::ostringstream msg;
    msg << "coordinates too large: the bounding-box diagonal (" << diag << ") overflows when "
        << (k == 3 ? "areas" : "volumes") << " are computed; rescale the mesh";
    fail(msg.str());
  }
  const double zero = options.zero_measure_tolerance * scale;
  const Eigen::VectorXd measure = element_measures(mesh);
  for (Index t = 0; t < mesh.element_count(); ++t) {
    if (!std::isfinite(measure(t))) {
      std::ostringstream msg;
      msg << (k == 3 ? "triangle " : "tetrahedron ") << t << ": its " << (k == 3 ? "area" : "volume")
          << " overflows (" << measure(t) << "); rescale the mesh";
      fail(msg.str());
    }
    if (measure(t) <= zero) {
      std::ostringstream msg;
      msg << (k == 3 ? "triangle " : "tetrahedron ") << t << " has zero " << (k == 3 ? "area" : "volume") << " ("
          << measure(t) << ")";
      fail(msg.str());
    }
    if (k == 4) {
      Eigen::Vector3d p[4];
      for (int a = 0; a < 4; ++a) p[a] = mesh.vertices.row(mesh.elements(t, a)).transpose();
      const double volume = signed_volume(p[0], p[1], p[2], p[3]);
      if (volume < 0.0) {
        std::ostringstream msg;
        msg << "tetrahedron " << t << " is inverted (signed volume " << volume << " < 0)";
        fail(msg.str());
      }
    }
  }
  const Eigen::VectorXd quality = element_quality(mesh, measure);
  for (Index t = 0; t < mesh.element_count(); ++t)
    if (quality(t) < options.minimum_quality) {
      std::ostringstream msg;
      msg << (k == 3 ? "triangle " : "tetrahedron ") << t << " is near-degenerate (quality " << quality(t) << " < "
          << options.minimum_quality << "; a sliver or needle makes the gradient operator ill-conditioned)";
      fail(msg.str());
    }
  if (k == 4 && options.sliver_quality > 0.0) {
    const QualitySummary summary = summarize(quality, true, options.sliver_quality);
    if (!summary.below.empty()) fail(summary.describe_below());
  }
  if (!options.allow_unreferenced_vertices) {
    std::vector<bool> used(mesh.vertex_count(), false);
    for (Index t = 0; t < mesh.element_count(); ++t)
      for (int a = 0; a < k; ++a) used[mesh.elements(t, a)] = true;
    Index unused = 0, first = -1;
    for (Index v = 0; v < mesh.vertex_count(); ++v)
      if (!used[v]) {
        if (first < 0) first = v;
        ++unused;
      }
    if (unused > 0)
      fail(std::to_string(unused) + " unreferenced vertices (first: vertex " + std::to_string(first) +
           "); remove them or constrain them");
  }
  InteriorFacets facets;
  try {
    facets = interior_facets(mesh);
  } catch (const MeshError& e) {
    fail(e.what());
  }
  if (k == 3) {
    const Eigen::VectorXi fans = vertex_fan_counts(mesh, facets);
    for (Index v = 0; v < mesh.vertex_count(); ++v)
      if (fans(v) > 1)
        fail("non-manifold vertex " + std::to_string(v) + ": " + std::to_string(fans(v)) +
             " separate fans of triangles meet there (bow-tie)");
  }
  return facets;
}

Index coincident_vertex_count(const Mesh& mesh) {
  std::vector<Index> order(static_cast<size_t>(mesh.vertex_count()));
  std::iota(order.begin(), order.end(), Index(0));
  auto position_less = [&](Index a, Index b) {
    for (int c = 0; c < mesh.dimension(); ++c)
      if (mesh.vertices(a, c) != mesh.vertices(b, c)) return mesh.vertices(a, c) < mesh.vertices(b, c);
    return a < b;
  };
  auto same_position = [&](Index a, Index b) {
    for (int c = 0; c < mesh.dimension(); ++c)
      if (mesh.vertices(a, c) != mesh.vertices(b, c)) return false;
    return true;
  };
  std::sort(order.begin(), order.end(), position_less);
  Index coincident = 0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i + 1;
    while (j < order.size() && same_position(order[i], order[j])) ++j;
    if (j - i > 1) coincident += static_cast<Index>(j - i);
    i = j;
  }
  return coincident;
}

}  // namespace sqe
