#include "sqe/mesh_refinement.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "sqe/errors.h"

namespace sqe {

namespace {

using Edge = std::pair<Index, Index>;

Edge sorted_edge(Index a, Index b) { return a < b ? Edge{a, b} : Edge{b, a}; }

}  // namespace

Mesh subdivide_triangles(const Mesh& mesh) {
  if (mesh.simplex_size() != 3) throw InvalidArgument("subdivide_triangles needs a triangle mesh");
  std::map<Edge, Index> midpoint;
  std::vector<Eigen::VectorXd> added;
  auto midpoint_of = [&](Index a, Index b) {
    const auto [it, inserted] = midpoint.emplace(sorted_edge(a, b), mesh.vertex_count() + static_cast<Index>(added.size()));
    if (inserted) added.push_back(0.5 * (mesh.vertices.row(a) + mesh.vertices.row(b)).transpose());
    return it->second;
  };
  Mesh out;
  out.elements.resize(4 * mesh.element_count(), 3);
  for (Index t = 0; t < mesh.element_count(); ++t) {
    const Index a = mesh.elements(t, 0), b = mesh.elements(t, 1), c = mesh.elements(t, 2);
    const Index ab = midpoint_of(a, b), bc = midpoint_of(b, c), ca = midpoint_of(c, a);
    out.elements.row(4 * t) << a, ab, ca;
    out.elements.row(4 * t + 1) << ab, b, bc;
    out.elements.row(4 * t + 2) << ca, bc, c;
    out.elements.row(4 * t + 3) << ab, bc, ca;
  }
  out.vertices.resize(mesh.vertex_count() + static_cast<Index>(added.size()), mesh.dimension());
  out.vertices.topRows(mesh.vertex_count()) = mesh.vertices;
  for (size_t k = 0; k < added.size(); ++k) out.vertices.row(mesh.vertex_count() + static_cast<Index>(k)) = added[k].transpose();
  return out;
}

Mesh refine_triangles(const Mesh& mesh, const std::vector<bool>& marked_in) {
  if (mesh.simplex_size() != 3) throw InvalidArgument("refine_triangles needs a triangle mesh");
  if (static_cast<Index>(marked_in.size()) != mesh.element_count())
    throw InvalidArgument("refine_triangles got " + std::to_string(marked_in.size()) + " flags for " +
                          std::to_string(mesh.element_count()) + " triangles");
  std::map<Edge, std::vector<Index>> edge_triangles;
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int k = 0; k < 3; ++k) edge_triangles[sorted_edge(mesh.elements(t, k), mesh.elements(t, (k + 1) % 3))].push_back(t);
  auto neighbours = [&](Index t) {
    std::vector<Index> out;
    for (int k = 0; k < 3; ++k)
      for (Index u : edge_triangles[sorted_edge(mesh.elements(t, k), mesh.elements(t, (k + 1) % 3))])
        if (u != t) out.push_back(u);
    return out;
  };
  std::vector<bool> marked = marked_in;
  for (bool changed = true; changed;) {
    changed = false;
    for (Index t = 0; t < mesh.element_count(); ++t) {
      if (marked[t]) continue;
      int split = 0;
      for (Index u : neighbours(t)) split += marked[u] ? 1 : 0;
      if (split >= 2) marked[t] = changed = true;
    }
  }
  std::map<Edge, Index> midpoint;
  std::vector<Eigen::VectorXd> added;
  for (Index t = 0; t < mesh.element_count(); ++t)
    if (marked[t])
      for (int k = 0; k < 3; ++k) {
        const Index a = mesh.elements(t, k), b = mesh.elements(t, (k + 1) % 3);
        if (midpoint.emplace(sorted_edge(a, b), mesh.vertex_count() + static_cast<Index>(added.size())).second)
          added.push_back(0.5 * (mesh.vertices.row(a) + mesh.vertices.row(b)).transpose());
      }
  std::vector<Eigen::Vector3i> triangles;
  for (Index t = 0; t < mesh.element_count(); ++t) {
    const Index v[3] = {mesh.elements(t, 0), mesh.elements(t, 1), mesh.elements(t, 2)};
    if (marked[t]) {
      const Index ab = midpoint.at(sorted_edge(v[0], v[1])), bc = midpoint.at(sorted_edge(v[1], v[2])),
                  ca = midpoint.at(sorted_edge(v[2], v[0]));
      triangles.emplace_back(v[0], ab, ca);
      triangles.emplace_back(ab, v[1], bc);
      triangles.emplace_back(ca, bc, v[2]);
      triangles.emplace_back(ab, bc, ca);
      continue;
    }
    int split_edge = -1;
    for (int k = 0; k < 3; ++k)
      if (midpoint.count(sorted_edge(v[k], v[(k + 1) % 3]))) split_edge = k;
    if (split_edge < 0) {
      triangles.emplace_back(v[0], v[1], v[2]);
      continue;
    }
    const Index a = v[split_edge], b = v[(split_edge + 1) % 3], c = v[(split_edge + 2) % 3];
    const Index m = midpoint.at(sorted_edge(a, b));
    triangles.emplace_back(a, m, c);
    triangles.emplace_back(m, b, c);
  }
  Mesh out;
  out.elements.resize(static_cast<Index>(triangles.size()), 3);
  for (size_t t = 0; t < triangles.size(); ++t) out.elements.row(static_cast<Index>(t)) = triangles[t].transpose();
  out.vertices.resize(mesh.vertex_count() + static_cast<Index>(added.size()), mesh.dimension());
  out.vertices.topRows(mesh.vertex_count()) = mesh.vertices;
  for (size_t k = 0; k < added.size(); ++k) out.vertices.row(mesh.vertex_count() + static_cast<Index>(k)) = added[k].transpose();
  return out;
}

Mesh jitter_interior_vertices(const Mesh& mesh, double amplitude, unsigned seed) {
  if (!mesh.is_planar()) throw InvalidArgument("jitter_interior_vertices needs a planar triangle mesh");
  if (!(amplitude >= 0.0 && amplitude < 0.5))
    throw InvalidArgument("jitter_interior_vertices needs an amplitude in [0, 0.5), got " + std::to_string(amplitude));
  std::map<Edge, int> edge_uses;
  std::vector<std::vector<Index>> incident(mesh.vertex_count());
  std::vector<double> shortest(mesh.vertex_count(), INFINITY);
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Index a = mesh.elements(t, k), b = mesh.elements(t, (k + 1) % 3);
      ++edge_uses[sorted_edge(a, b)];
      incident[a].push_back(t);
      const double length = (mesh.vertices.row(a) - mesh.vertices.row(b)).norm();
      shortest[a] = std::min(shortest[a], length);
      shortest[b] = std::min(shortest[b], length);
    }
  std::vector<bool> boundary(mesh.vertex_count(), false);
  for (const auto& [edge, uses] : edge_uses)
    if (uses == 1) boundary[edge.first] = boundary[edge.second] = true;

  Mesh out = mesh;
  auto area = [&](Index t) {
    return signed_area(out.vertices.row(out.elements(t, 0)).transpose(), out.vertices.row(out.elements(t, 1)).transpose(),
                       out.vertices.row(out.elements(t, 2)).transpose());
  };
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    const double radius = amplitude * shortest[v] * std::sqrt(unit(rng)), angle = 2.0 * M_PI * unit(rng);
    if (boundary[v] || incident[v].empty()) continue;
    const Eigen::RowVector2d rest = out.vertices.row(v);
    Eigen::RowVector2d offset(radius * std::cos(angle), radius * std::sin(angle));
    for (int attempt = 0; attempt < 5; ++attempt, offset *= 0.5) {
      out.vertices.row(v) = rest + offset;
      // Keep every incident triangle at least a quarter of its area before the move.
      bool valid = true;
      for (Index t : incident[v]) {
        out.vertices.row(v) = rest;
        const double before = area(t);
        out.vertices.row(v) = rest + offset;
        if (!(area(t) > 0.25 * before)) valid = false;
      }
      if (valid) break;
      out.vertices.row(v) = rest;
    }
  }
  return out;
}

}  // namespace sqe
