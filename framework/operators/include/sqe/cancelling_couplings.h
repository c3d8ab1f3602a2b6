#pragma once
// Entries of E^T A_n E that cancel between elements by construction. Assembly sums each element's
// contribution, so where the contributions cancel analytically the product keeps round-off
// (1e-14 instead of 0) as stored entries; an energy that knows them says so, and the factorised
// matrix leaves them out as the structural zeros they are (not by a threshold on magnitude).
#include "sqe/types.h"

namespace sqe {

/// Pairs of unknowns (columns of E) whose entry of E^T A_n E is zero analytically. In general
/// that holds for the plain integration A_n only (Norm::integrates_by_measure): the variation
/// term of W_n (beta > 0) couples neighbouring elements, and the terms no longer cancel, unless
/// cancel_in_facet_jumps() says they do there too. Must be symmetric, false on the diagonal,
/// and safe to call from several threads.
class CancellingCouplings {
 public:
  virtual ~CancellingCouplings() = default;
  /// Whether entry (row, col) of E^T A_n E is zero analytically.
  virtual bool cancels(Index row, Index col) const = 0;
  /// Whether the pairs are zero in (D_n E)^T B_n (D_n E) as well, for any facet weights B: the
  /// jump of E u across every interior facet has them cancel on its own (planar ASAP: the jump
  /// of a continuous P1 field's gradient across an edge is normal to it, and the u-v terms of
  /// two normal vectors cancel). Then they are zero in E^T W_n E for every beta
  /// (Norm::integrates_by_measure_and_facet_jumps). The default: false.
  virtual bool cancel_in_facet_jumps() const { return false; }
};

}  // namespace sqe
