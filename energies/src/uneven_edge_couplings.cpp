#include "uneven_edge_couplings.h"

#include <algorithm>
#include <utility>

namespace sqe {
namespace {

/// Unknowns 2 i + c (c = 0: u, 1: v). A u-v pair cancels unless its vertices are the two ends of
/// an uneven edge; u-u and v-v pairs (the Laplacian) never do.
class UnevenEdgeCouplings final : public CancellingCouplings {
 public:
  UnevenEdgeCouplings(const Mesh& mesh, const std::vector<signed char>& orientation, bool in_facet_jumps)
      : on_uneven_edge_(static_cast<size_t>(mesh.vertex_count()), 0), in_facet_jumps_(in_facet_jumps) {
    // Each triangle edge under its smaller vertex (a counting sort: one pass to count, one to
    // place) with its signed traversal; an edge is uneven when they do not sum to 0.
    const Index V = mesh.vertex_count(), T = mesh.element_count();
    std::vector<int> start(static_cast<size_t>(V) + 1, 0);
    for (Index t = 0; t < T; ++t)
      for (int k = 0; k < 3; ++k) ++start[std::min(mesh.elements(t, k), mesh.elements(t, (k + 1) % 3)) + 1];
    for (Index v = 0; v < V; ++v) start[v + 1] += start[v];
    std::vector<std::pair<Index, int>> larger(static_cast<size_t>(start[V]));  // (larger vertex, +-1)
    std::vector<int> next(start.begin(), start.end() - 1);
    for (Index t = 0; t < T; ++t) {
      const int sign = orientation.empty() ? 1 : orientation[static_cast<size_t>(t)];
      for (int k = 0; k < 3; ++k) {
        const Index a = mesh.elements(t, k), b = mesh.elements(t, (k + 1) % 3);
        larger[next[std::min(a, b)]++] = {std::max(a, b), a < b ? sign : -sign};
      }
    }
    for (Index v = 0; v < V; ++v) {
      const auto first = larger.begin() + start[v], last = larger.begin() + start[v + 1];
      std::sort(first, last);  // a few edges per vertex
      for (auto p = first; p != last;) {
        int balance = 0;
        auto q = p;
        for (; q != last && q->first == p->first; ++q) balance += q->second;
        if (balance != 0) {
          uneven_.push_back(key(v, p->first));  // in increasing order of key
          on_uneven_edge_[v] = 1;
          on_uneven_edge_[p->first] = 1;
        }
        p = q;
      }
    }
  }

  bool cancels(Index row, Index col) const override {
    if (((row ^ col) & 1) == 0) return false;  // u-u or v-v: the Laplacian
    const Index i = row / 2, j = col / 2;
    if (i == j) return true;  // g_i x g_i = 0 in every triangle
    if (!on_uneven_edge_[i] || !on_uneven_edge_[j]) return true;
    return !std::binary_search(uneven_.begin(), uneven_.end(), key(i, j));
  }
  bool cancel_in_facet_jumps() const override { return in_facet_jumps_; }

 private:
  static std::uint64_t key(Index a, Index b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
  }
  std::vector<std::uint64_t> uneven_;  // sorted keys of the edges whose couplings stay
  std::vector<char> on_uneven_edge_;   // per vertex: an end of such an edge
  bool in_facet_jumps_;
};

}  // namespace

std::shared_ptr<const CancellingCouplings> uneven_edge_couplings(const Mesh& mesh,
                                                                 const std::vector<signed char>& orientation,
                                                                 bool in_facet_jumps) {
  return std::make_shared<UnevenEdgeCouplings>(mesh, orientation, in_facet_jumps);
}

}  // namespace sqe
