#pragma once
// The u-v couplings of a conformal-type energy (LSCM, planar ASAP) that cancel in E^T A_n E:
// every triangle adds a constant +-1/2 (times the energy's scale) to (u_i, v_j) for each of its
// edges ij, the sign given by the direction it runs the edge in, so only edges whose triangles
// do not run them equally often both ways (boundary edges of an oriented mesh) keep theirs.
#include <cstdint>
#include <memory>
#include <vector>

#include "sqe/cancelling_couplings.h"
#include "sqe/mesh.h"

namespace sqe {

/// Unknowns 2 i + c (c = 0: u, 1: v of vertex i). A u-v pair cancels unless its vertices are the
/// two ends of an uneven edge: one whose traversals, each counted +1 smaller -> larger vertex
/// and -1 the other way and multiplied by its triangle's `orientation`, do not sum to 0.
/// `orientation`: +1 or -1 per triangle (the sign of its contribution), empty: all +1.  |T|
/// `in_facet_jumps`: what cancel_in_facet_jumps() returns.
std::shared_ptr<const CancellingCouplings> uneven_edge_couplings(const Mesh& mesh,
                                                                 const std::vector<signed char>& orientation,
                                                                 bool in_facet_jumps);

}  // namespace sqe
