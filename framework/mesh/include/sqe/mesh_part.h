#pragma once
// One process's part of a mesh partitioned over several processes (a distributed solve, e.g. the
// petsc backend under mpirun): the elements it owns, the ghost elements its facet terms reach,
// and a sum over the processes that the framework calls without depending on MPI.
#include <cstddef>
#include <algorithm>
#include <functional>
#include <memory>
#include <vector>

#include "sqe/topology.h"
#include "sqe/types.h"

namespace sqe {

/// Adds `count` doubles element-wise over every process, in place, leaving the same bits on
/// every process (a collective call: every process calls it in the same order).
using ProcessSum = std::function<void(double* values, std::size_t count)>;

/// What the solve measured on this process, for the run report (written by the minimizer).
struct MeshPartFigures {
  double assembly_seconds = 0;  // E's rows of the assembled elements
  double setup_seconds = 0;     // E^T W_r E, elimination, hand-over and factorisation
  long long partial_nonzeros = 0;  // of this process's share of the factorised block
};

/// The rule: element t belongs to rank owner[t]; an interior facet to the owner of its smaller
/// element index. Process r's share of W_n = (1-beta) A_n + beta D_n^T B_n D_n is the A-terms
/// of its elements and the D-terms of its facets, so the shares sum to W_n exactly; it needs
/// E's rows of its elements and of the other element of each of its facets (the ghosts).
struct MeshPart {
  int rank = 0;  // this process, in [0, size)
  int size = 1;  // the processes
  std::vector<int> owner;       // the owning rank of every element                     |T|
  std::vector<char> assembled;  // 1 for this process's elements and ghosts            |T|
  Index owned = 0;   // elements owned here
  Index ghosts = 0;  // elements assembled here but owned by another process
  ProcessSum sum;    // over every process (empty when size is 1)
  std::shared_ptr<MeshPartFigures> figures = std::make_shared<MeshPartFigures>();

  bool owns_element(Index t) const { return owner[static_cast<size_t>(t)] == rank; }
  bool owns_facet(const InteriorFacets& facets, Index e) const {
    return owns_element(std::min(facets.left(e), facets.right(e)));
  }
  /// `value` summed over the processes.
  double summed(double value) const;
  /// `values` summed entry by entry over the processes, in place.
  void sum_in_place(std::vector<double>& values) const;
};

/// Process `rank` of `size`'s part of `mesh` with contiguous blocks of elements (element order:
/// the first |T| / size, one more on the first |T| % size ranks), deterministic. `sum`: the
/// processes' sum (required when size > 1). Throws InvalidArgument for a rank out of [0, size),
/// size < 1, more processes than elements, or no sum for size > 1.
MeshPart contiguous_mesh_part(const Mesh& mesh, int rank, int size, ProcessSum sum);

}  // namespace sqe
