#include "sqe/mesh.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>
#include <vector>

#include "sqe/errors.h"

namespace sqe {

double bounding_box_diagonal(const Eigen::MatrixXd& vertices) {
  if (vertices.rows() == 0) return 0.0;
  return (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();
}

namespace {

/// The vertex of largest |z| and that |z| (-1, 0 without vertices); `vertices` has 3 columns.
std::pair<Index, double> farthest_from_plane(const Eigen::MatrixXd& vertices) {
  Index worst = -1;
  double worst_z = 0.0;
  for (Index i = 0; i < vertices.rows(); ++i) {
    const double z = std::abs(vertices(i, 2));
    if (z > worst_z) {
      worst_z = z;
      worst = i;
    }
  }
  return {worst, worst_z};
}

Mesh dropped_z(Mesh mesh) {
  mesh.vertices = mesh.vertices.leftCols(2).eval();
  return mesh;
}

}  // namespace

Mesh to_planar(const Mesh& mesh, double relative_tolerance) {
  if (mesh.is_tetrahedral()) throw MeshError("a planar triangle mesh is needed, got a tetrahedral mesh");
  if (mesh.dimension() == 2) return mesh;
  if (mesh.dimension() != 3) throw MeshError("vertices must have 2 or 3 coordinates");
  const double limit = relative_tolerance * bounding_box_diagonal(mesh.vertices);
  const auto [worst, worst_z] = farthest_from_plane(mesh.vertices);
  if (worst_z > limit) {
    std::ostringstream msg;
    msg << "mesh is not planar: vertex " << worst << " has |z| = " << worst_z << " > "
        << relative_tolerance << " x bounding-box diagonal = " << limit;
    throw MeshError(msg.str());
  }
  return dropped_z(mesh);
}

Mesh planar_if_flat(Mesh mesh, double relative_tolerance) {
  if (mesh.is_tetrahedral() || mesh.dimension() != 3) return mesh;
  const double limit = relative_tolerance * bounding_box_diagonal(mesh.vertices);
  if (farthest_from_plane(mesh.vertices).second > limit) return mesh;
  return dropped_z(std::move(mesh));
}

double signed_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y()));
}

double signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

namespace {
Eigen::Vector3d position3(const Mesh& mesh, Index v) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  p.head(mesh.dimension()) = mesh.vertices.row(v).transpose();
  return p;
}
}  // namespace

Eigen::VectorXd element_measures(const Mesh& mesh) {
  Eigen::VectorXd measure(mesh.element_count());
  tbb::parallel_for(tbb::blocked_range<Index>(0, mesh.element_count(), 4096), [&](const tbb::blocked_range<Index>& range) {
    for (Index t = range.begin(); t != range.end(); ++t) {
      const Eigen::Vector3d a = position3(mesh, mesh.elements(t, 0));
      const Eigen::Vector3d b = position3(mesh, mesh.elements(t, 1));
      const Eigen::Vector3d c = position3(mesh, mesh.elements(t, 2));
      if (mesh.is_tetrahedral()) {
        measure(t) = std::abs(signed_volume(a, b, c, position3(mesh, mesh.elements(t, 3))));
      } else {
        measure(t) = 0.5 * (b - a).cross(c - a).norm();
      }
    }
  });
  return measure;
}

Eigen::Vector3d point3(const Mesh& mesh, Index v) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  p.head(mesh.dimension()) = mesh.vertices.row(v).transpose();
  return p;
}

double mean_edge_length(const Mesh& mesh) {
  const int k = mesh.simplex_size();
  double sum = 0.0;
  long count = 0;
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b) {
        sum += (mesh.vertices.row(mesh.elements(t, a)) - mesh.vertices.row(mesh.elements(t, b))).norm();
        ++count;
      }
  return count == 0 ? 0.0 : sum / static_cast<double>(count);
}

std::uint64_t mesh_fingerprint(const Mesh& mesh) {
  constexpr std::uint64_t kBasis = 1469598103934665603ull, kPrime = 1099511628211ull;
  auto fnv = [](std::uint64_t hash, const unsigned char* p, size_t bytes) {
    for (size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * kPrime;
    return hash;
  };
  // FNV-1a of fixed 64 KiB chunks in parallel, then of the chunk hashes in order: the same value
  // for any number of threads (a serial FNV would walk the whole mesh byte by byte).
  constexpr size_t kChunk = size_t{1} << 16;
  auto chunked = [&](std::uint64_t hash, const void* data, size_t bytes) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    const size_t chunks = (bytes + kChunk - 1) / kChunk;
    std::vector<std::uint64_t> parts(chunks);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t c = range.begin(); c != range.end(); ++c)
        parts[c] = fnv(kBasis, p + c * kChunk, std::min(kChunk, bytes - c * kChunk));
    });
    return fnv(hash, reinterpret_cast<const unsigned char*>(parts.data()), sizeof(std::uint64_t) * chunks);
  };
  const std::int64_t shape[4] = {mesh.vertices.rows(), mesh.vertices.cols(), mesh.elements.rows(), mesh.elements.cols()};
  std::uint64_t hash = fnv(kBasis, reinterpret_cast<const unsigned char*>(shape), sizeof(shape));
  hash = chunked(hash, mesh.vertices.data(), sizeof(double) * static_cast<size_t>(mesh.vertices.size()));
  return chunked(hash, mesh.elements.data(), sizeof(int) * static_cast<size_t>(mesh.elements.size()));
}

}  // namespace sqe
