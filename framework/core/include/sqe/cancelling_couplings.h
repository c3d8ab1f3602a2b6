#pragma once
// Entries of E^T A_n E that cancel between elements by construction. Assembly sums each element's
// contribution, so where the contributions cancel analytically the product keeps round-off
// (1e-14 instead of 0) as stored entries; an energy that knows them says so, and the factorised
// matrix leaves them out as the structural zeros they are (not by a threshold on magnitude).
#include "sqe/types.h"

namespace sqe {

/// Pairs of unknowns (columns of E) whose entry of E^T A_n E is zero analytically. Holds for the
/// plain integration A_n only (Norm::integrates_by_measure): W_n with beta > 0 weights the
/// elements differently and couples neighbours, and the terms no longer cancel. Must be
/// symmetric, false on the diagonal, and safe to call from several threads.
class CancellingCouplings {
 public:
  virtual ~CancellingCouplings() = default;
  /// Whether entry (row, col) of E^T A_n E is zero analytically.
  virtual bool cancels(Index row, Index col) const = 0;
};

}  // namespace sqe
