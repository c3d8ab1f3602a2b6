#pragma once
// E^T W_n E of the piecewise-constant smoothing norm (sec. 4.1, eq. 9) assembled from E directly,
// without forming D_n E. With e_r row r of E (element t(r) = r / n, component a(r) = r % n),
//   E^T W_n E = sum_r c_t(r) e_r^T e_r - sum_e b_e sum_a (e_{n l(e) + a}^T e_{n r(e) + a} + transposed),
//   c_t = (1 - beta) A_t + beta sum_{e next to t} B_e,   b_e = beta B_e,
// which is (1 - beta) E^T A_n E + beta (D_n E)^T B_n (D_n E) expanded per facet. The pattern is
// the one of that product (the same structural entries, explicit zeros included). Every column is
// gathered by one task in a fixed order: the same bits for any thread count.
#include <Eigen/Core>
#include <vector>

#include "sqe/topology.h"
#include "sqe/types.h"

namespace sqe {

/// For every element, its neighbours across interior facets and the couplings b_e, in increasing
/// facet order: neighbour[outer[t] .. outer[t+1]) and coupling[...] (|T| + 1, 2|Ei|, 2|Ei|).
struct ElementCouplings {
  std::vector<int> outer;
  std::vector<int> neighbour;
  std::vector<double> coupling;
};

/// For every element, its interior facets in increasing order: facet[outer[t] .. outer[t+1])
/// (|T| + 1, 2|Ei|). Built in parallel; the result does not depend on the threads.
struct ElementFacets {
  std::vector<int> outer;
  std::vector<int> facet;
};
ElementFacets element_facets(const InteriorFacets& facets, Index elements);

/// The couplings of `facets` on a mesh of `elements` elements with b_e = facet_couplings(e)
/// (|Ei| entries).
ElementCouplings element_couplings(const InteriorFacets& facets, Index elements, const Eigen::VectorXd& facet_couplings);
/// The same from the facets around every element (element_facets(facets, elements)).
ElementCouplings element_couplings(const InteriorFacets& facets, const ElementFacets& around,
                                   const Eigen::VectorXd& facet_couplings);

/// The pattern of E^T W_n E for one pattern of E, and its values for any E of that pattern: build()
/// once, then refill() after E's values changed in place (a flow's time steps) costs the numeric
/// pass only. The couplings are kept by reference and must outlive this object.
class SmoothedNormalMatrix {
 public:
  /// n: rows of E per element; diagonal: c_t (|T|); couplings: b_e per element (element_couplings).
  /// Throws InvalidArgument when diagonal and couplings do not have one entry per element.
  SmoothedNormalMatrix(int n, Eigen::VectorXd diagonal, const ElementCouplings& couplings);
  SmoothedNormalMatrix(int n, Eigen::VectorXd diagonal, const ElementCouplings&& couplings) = delete;

  /// E^T W_n E (N x N, symmetric, both triangles stored, sorted rows) for E (n|T| x N, CSR), and
  /// remembers E's pattern for refill. Throws InvalidArgument when E does not have n|T| rows.
  SparseMatrix build(const RowMatrix& E);
  /// Overwrites the values of `normal` (the result of build() or an earlier refill for E's
  /// pattern) with E^T W_n E for E's current values. Returns false, leaving `normal` untouched,
  /// when E's shape or pattern is not the one build() saw, or `normal` is not the built pattern.
  bool refill(const RowMatrix& E, SparseMatrix& normal) const;

 private:
  int n_;
  Eigen::VectorXd diagonal_;
  const ElementCouplings& couplings_;
  // E's pattern when built, and its columns: for column j, the rows csc_row[csc_outer[j] ..]
  // (increasing) whose values are E.valuePtr()[csc_source[...]].
  Index rows_ = -1, cols_ = -1;
  std::vector<int> e_outer_, e_inner_;
  std::vector<int> csc_outer_, csc_row_, csc_source_;
  std::vector<int> outer_, inner_;  // the built E^T W_n E pattern

  /// Calls visit(k, value) for every contribution to column j of E^T W_n E, in a fixed order.
  template <class Visit>
  void for_each_contribution(const RowMatrix& E, Index j, Visit&& visit) const;
};

}  // namespace sqe
