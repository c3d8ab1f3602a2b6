#include "sqe/topology.h"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <sstream>

#include "sqe/errors.h"
#include "bucket_sort.h"

namespace sqe {
namespace {

using Triple = std::array<Index, 3>;

// Written out: std::array's == calls memcmp, which is slow in this hot comparison.
bool same(const Triple& a, const Triple& b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }
bool before(const Triple& a, const Triple& b) {
  if (a[0] != b[0]) return a[0] < b[0];
  return a[1] != b[1] ? a[1] < b[1] : a[2] < b[2];
}

/// One side of a facet: its sorted vertices, the element it belongs to and its orientation.
struct HalfFacet {
  Triple key;  // sorted vertices, unused slot = -1
  Index element;
  Triple oriented;
  // A total order (the orientation decides between two sides of one degenerate element), so
  // the sorted sequence is unique however it is sorted.
  bool operator<(const HalfFacet& o) const {
    if (!same(key, o.key)) return before(key, o.key);
    return element != o.element ? element < o.element : before(oriented, o.oriented);
  }
};

/// Every element's facets, sorted by (key, element): bucketed by their smallest vertex, then
/// each bucket sorted on its own, in parallel. Out-of-range or negative vertices go to the last
/// bucket (readers and Mesh checks refuse them earlier; this keeps the sort safe regardless).
/// A mesh's half-facets grouped by bucket: bucket b holds those whose smallest vertex is b
/// (values[start[b] .. start[b + 1]), sorted), the last bucket the out-of-range ones.
/// (The values are left uninitialised before the parallel scatter: a serial zeroing of them
/// would cost about as much as the scatter.)
using HalfFacetAllocator = detail::UninitializedAllocator<HalfFacet>;
using BucketedHalfFacets = detail::Buckets<HalfFacet, HalfFacetAllocator>;

HalfFacet half_facet(const Mesh& mesh, Index t, int a) {
  HalfFacet h{{-1, -1, -1}, t, {-1, -1, -1}};
  if (mesh.simplex_size() == 3) {
    h.oriented = {mesh.elements(t, a), mesh.elements(t, (a + 1) % 3), -1};
    h.key = {std::min(h.oriented[0], h.oriented[1]), std::max(h.oriented[0], h.oriented[1]), -1};
  } else {
    int slot = 0;
    for (int b = 0; b < 4; ++b)
      if (b != a) h.oriented[slot++] = mesh.elements(t, b);
    h.key = h.oriented;
    std::sort(h.key.begin(), h.key.end());
  }
  return h;
}

BucketedHalfFacets half_facets(const Mesh& mesh) {
  const int k = mesh.simplex_size();
  const Index buckets = mesh.vertex_count() + 1;
  auto bucket_of = [&](const HalfFacet& h) { return h.key[0] >= 0 && h.key[0] < mesh.vertex_count() ? h.key[0] : buckets - 1; };
  return detail::bucket_sort<HalfFacet, HalfFacetAllocator>(buckets, mesh.element_count(), [&](Index t, const auto& put) {
    for (int a = 0; a < k; ++a) {
      const HalfFacet h = half_facet(mesh, t, a);
      put(bucket_of(h), h);
    }
  });
}

std::string facet_name(const HalfFacet& h, int k) {
  std::ostringstream s;
  s << (k == 3 ? "edge (" : "face (") << h.key[0] << ", " << h.key[1];
  if (k == 4) s << ", " << h.key[2];
  s << ")";
  return s.str();
}

struct UnionFind {
  std::vector<Index> parent;
  explicit UnionFind(Index n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  Index find(Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

InteriorFacets interior_facets(const Mesh& mesh) {
  const int k = mesh.simplex_size();
  const BucketedHalfFacets bucketed = half_facets(mesh);
  const auto& halves = bucketed.values;
  const Index buckets = static_cast<Index>(bucketed.start.size()) - 1;
  // The sides of one facet share their smallest vertex, so every bucket is read on its own:
  // counted, then written at its offset, in parallel. visit(l, r) for each interior facet of
  // bucket b in order; throws MeshError for the first non-manifold or inconsistent facet.
  auto scan = [&](Index b, auto&& visit) {
    for (Index i = bucketed.start[b]; i < bucketed.start[b + 1];) {
      Index j = i;
      while (j < bucketed.start[b + 1] && same(halves[j].key, halves[i].key)) ++j;
      if (j - i > 2) {
        std::ostringstream msg;
        msg << "non-manifold " << facet_name(halves[i], k) << ": shared by " << (j - i) << " elements (";
        for (Index a = i; a < j; ++a) msg << (a > i ? ", " : "") << halves[a].element;
        msg << ")";
        throw MeshError(msg.str());
      }
      if (j - i == 2) {
        const HalfFacet &h0 = halves[i], &h1 = halves[i + 1];
        if (k == 3 && h0.oriented[0] == h1.oriented[0]) {
          std::ostringstream msg;
          msg << "inconsistent orientation: triangles " << h0.element << " and " << h1.element << " both traverse "
              << "edge " << h0.oriented[0] << " -> " << h0.oriented[1];
          throw MeshError(msg.str());
        }
        // Left is the element in which a triangle edge runs from its smaller to its larger vertex.
        const bool first_is_left = k == 3 ? h0.oriented[0] < h0.oriented[1] : true;
        visit(first_is_left ? h0 : h1, first_is_left ? h1 : h0);
      }
      i = j;
    }
  };
  // Per bucket: interior facets, or -1 when the bucket holds an error (thrown below, the first
  // in bucket order: the one a serial scan would meet first).
  std::vector<Index> offset(static_cast<size_t>(buckets) + 1, 0);
  tbb::parallel_for(tbb::blocked_range<Index>(0, buckets, 1024), [&](const tbb::blocked_range<Index>& range) {
    for (Index b = range.begin(); b != range.end(); ++b) {
      Index n = 0;
      try {
        scan(b, [&](const HalfFacet&, const HalfFacet&) { ++n; });
      } catch (const MeshError&) {
        n = -1;
      }
      offset[b + 1] = n;
    }
  });
  for (Index b = 0; b < buckets; ++b) {
    if (offset[b + 1] < 0) scan(b, [](const HalfFacet&, const HalfFacet&) {});  // throws
    offset[b + 1] += offset[b];
  }
  InteriorFacets facets;
  const Index count = offset[buckets];
  facets.vertices.resize(count, k - 1);
  facets.left.resize(count);
  facets.right.resize(count);
  tbb::parallel_for(tbb::blocked_range<Index>(0, buckets, 1024), [&](const tbb::blocked_range<Index>& range) {
    for (Index b = range.begin(); b != range.end(); ++b) {
      Index e = offset[b];
      scan(b, [&](const HalfFacet& l, const HalfFacet& r) {
        for (int a = 0; a < k - 1; ++a) facets.vertices(e, a) = l.oriented[a];
        facets.left(e) = l.element;
        facets.right(e) = r.element;
        ++e;
      });
    }
  });
  return facets;
}

Eigen::VectorXd facet_measures(const Mesh& mesh, const InteriorFacets& facets) {
  Eigen::VectorXd measure(facets.count());
  tbb::parallel_for(tbb::blocked_range<Index>(0, facets.count(), 4096), [&](const tbb::blocked_range<Index>& range) {
    for (Index e = range.begin(); e != range.end(); ++e) {
      if (facets.vertices.cols() == 2) {
        measure(e) = (mesh.vertices.row(facets.vertices(e, 0)) - mesh.vertices.row(facets.vertices(e, 1))).norm();
      } else {
        const Eigen::Vector3d a = mesh.vertices.row(facets.vertices(e, 0)).transpose();
        const Eigen::Vector3d b = mesh.vertices.row(facets.vertices(e, 1)).transpose();
        const Eigen::Vector3d c = mesh.vertices.row(facets.vertices(e, 2)).transpose();
        measure(e) = 0.5 * (b - a).cross(c - a).norm();
      }
    }
  });
  return measure;
}

namespace {

/// The loops of boundary half-edges given in increasing order of their HalfFacet (each a -> b
/// along its triangle): followed from the smallest start vertex left.
std::vector<std::vector<Index>> follow_boundary(const std::vector<HalfFacet>& boundary) {
  std::multimap<Index, Index> next;  // boundary half-edge a -> b
  for (const HalfFacet& h : boundary) next.emplace(h.oriented[0], h.oriented[1]);
  std::vector<std::vector<Index>> loops;
  while (!next.empty()) {
    std::vector<Index> loop;
    const Index start = next.begin()->first;
    Index current = start;
    for (;;) {
      auto it = next.find(current);
      if (it == next.end()) break;
      loop.push_back(current);
      current = it->second;
      next.erase(it);
      if (current == start) break;
    }
    loops.push_back(loop);
  }
  return loops;
}

}  // namespace

std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh) {
  if (mesh.simplex_size() != 3) throw InvalidArgument("boundary_loops needs a triangle mesh");
  const BucketedHalfFacets bucketed = half_facets(mesh);
  const auto& halves = bucketed.values;
  std::vector<HalfFacet> boundary;  // the edges of one triangle only
  for (size_t i = 0; i < halves.size();) {
    size_t j = i;
    while (j < halves.size() && same(halves[j].key, halves[i].key)) ++j;
    if (j - i == 1) boundary.push_back(halves[i]);
    i = j;
  }
  return follow_boundary(boundary);
}

std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh, const InteriorFacets& facets) {
  if (mesh.simplex_size() != 3) throw InvalidArgument("boundary_loops needs a triangle mesh");
  // Edge a of a triangle (its vertices a, a + 1) is interior when a facet has the triangle on
  // one side; the other edges are the boundary, sorted as the half-edge sort would leave them.
  const Index T = mesh.element_count();
  std::vector<unsigned char> interior(static_cast<size_t>(T), 0);  // bit a: edge a
  auto mark = [&](Index t, Index u, Index v) {
    for (int a = 0; a < 3; ++a) {
      const Index p = mesh.elements(t, a), q = mesh.elements(t, (a + 1) % 3);
      if ((p == u && q == v) || (p == v && q == u)) interior[t] |= static_cast<unsigned char>(1 << a);
    }
  };
  for (Index e = 0; e < facets.count(); ++e) {
    if (facets.left(e) < 0 || facets.left(e) >= T || facets.right(e) < 0 || facets.right(e) >= T)
      throw InvalidArgument("boundary_loops: facet " + std::to_string(e) + " names an element out of range");
    mark(facets.left(e), facets.vertices(e, 0), facets.vertices(e, 1));
    mark(facets.right(e), facets.vertices(e, 0), facets.vertices(e, 1));
  }
  std::vector<HalfFacet> boundary;
  for (Index t = 0; t < T; ++t)
    for (int a = 0; a < 3; ++a)
      if (!(interior[t] & (1 << a))) boundary.push_back(half_facet(mesh, t, a));
  std::sort(boundary.begin(), boundary.end());
  return follow_boundary(boundary);
}

Components connected_components(const Mesh& mesh) {
  UnionFind sets(mesh.vertex_count());
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int a = 1; a < mesh.simplex_size(); ++a) sets.unite(mesh.elements(t, 0), mesh.elements(t, a));
  Components c;
  c.vertex_component.resize(mesh.vertex_count());
  std::vector<Index> label(mesh.vertex_count(), -1);
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    const Index root = sets.find(v);
    if (label[root] < 0) label[root] = c.count++;
    c.vertex_component(v) = label[root];
  }
  c.element_component.resize(mesh.element_count());
  for (Index t = 0; t < mesh.element_count(); ++t) c.element_component(t) = c.vertex_component(mesh.elements(t, 0));
  return c;
}

Eigen::VectorXi vertex_fan_counts(const Mesh& mesh, const InteriorFacets& facets) {
  if (mesh.simplex_size() != 3) throw InvalidArgument("vertex_fan_counts needs a triangle mesh");
  auto corner = [&](Index t, Index v) {
    for (int a = 0; a < 3; ++a)
      if (mesh.elements(t, a) == v) return 3 * t + a;
    return Index(-1);
  };
  UnionFind corners(3 * mesh.element_count());
  for (Index e = 0; e < facets.count(); ++e)
    for (int a = 0; a < 2; ++a) {
      const Index v = facets.vertices(e, a);
      corners.unite(corner(facets.left(e), v), corner(facets.right(e), v));
    }
  Eigen::VectorXi fans = Eigen::VectorXi::Zero(mesh.vertex_count());
  for (Index c = 0; c < 3 * mesh.element_count(); ++c)
    if (corners.find(c) == c) ++fans(mesh.elements(c / 3, c % 3));
  return fans;
}

}  // namespace sqe
