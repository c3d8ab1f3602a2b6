#pragma once
// Partitions of a mesh's elements over processes: the dual graph a graph partitioner reads, and
// one process's MeshPart from any owner of every element (sqe/mesh_part.h has the contiguous one).
#include <vector>

#include "sqe/mesh.h"
#include "sqe/mesh_part.h"
#include "sqe/types.h"

namespace sqe {

/// The elements' dual graph in compressed rows: element t is adjacent to
/// neighbours[offsets[t] .. offsets[t+1]) (increasing), the elements sharing an interior facet with
/// it. offsets: |T| + 1; neighbours: 2 x the interior facets.
struct DualGraph {
  std::vector<Index> offsets;
  std::vector<Index> neighbours;
  Index vertices() const { return static_cast<Index>(offsets.size()) - 1; }
};

DualGraph element_dual_graph(const Mesh& mesh);

/// Process `rank` of `size`'s part of `mesh` when element t belongs to `owner[t]` (|T| entries
/// in [0, size), every rank owning at least one): its elements, and the ghosts its facets reach
/// (a facet belongs to the owner of its smaller element index). Throws InvalidArgument for a rank
/// out of [0, size), size < 1, an owner list of the wrong length or out of range, a process owning
/// nothing, or no sum for size > 1.
MeshPart mesh_part_of_owners(const Mesh& mesh, int rank, int size, std::vector<int> owner, ProcessSum sum);

}  // namespace sqe
