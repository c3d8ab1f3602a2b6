#include "sqe/mesh_partition.h"

#include <algorithm>
#include <string>

#include "sqe/errors.h"
#include "sqe/topology.h"

namespace sqe {

DualGraph element_dual_graph(const Mesh& mesh) {
  const InteriorFacets facets = interior_facets(mesh);
  const Index elements = mesh.element_count();
  DualGraph graph;
  graph.offsets.assign(static_cast<size_t>(elements) + 1, 0);
  for (Index e = 0; e < facets.count(); ++e) {
    ++graph.offsets[static_cast<size_t>(facets.left(e)) + 1];
    ++graph.offsets[static_cast<size_t>(facets.right(e)) + 1];
  }
  for (size_t t = 0; t < static_cast<size_t>(elements); ++t) graph.offsets[t + 1] += graph.offsets[t];
  graph.neighbours.resize(static_cast<size_t>(graph.offsets.back()));
  std::vector<Index> next(graph.offsets.begin(), graph.offsets.end() - 1);
  for (Index e = 0; e < facets.count(); ++e) {
    const Index a = facets.left(e), b = facets.right(e);
    graph.neighbours[static_cast<size_t>(next[static_cast<size_t>(a)]++)] = b;
    graph.neighbours[static_cast<size_t>(next[static_cast<size_t>(b)]++)] = a;
  }
  for (Index t = 0; t < elements; ++t)
    std::sort(graph.neighbours.begin() + graph.offsets[static_cast<size_t>(t)],
              graph.neighbours.begin() + graph.offsets[static_cast<size_t>(t) + 1]);
  return graph;
}

MeshPart mesh_part_of_owners(const Mesh& mesh, int rank, int size, std::vector<int> owner, ProcessSum sum) {
  const Index elements = mesh.element_count();
  if (size < 1 || rank < 0 || rank >= size)
    throw InvalidArgument("mesh part: rank " + std::to_string(rank) + " of " + std::to_string(size) + " processes");
  if (size > 1 && !sum) throw InvalidArgument("mesh part: no sum over the processes");
  if (static_cast<Index>(owner.size()) != elements)
    throw InvalidArgument("mesh part: " + std::to_string(owner.size()) + " owners for " + std::to_string(elements) +
                          " elements");
  std::vector<Index> counts(static_cast<size_t>(size), 0);
  for (size_t t = 0; t < owner.size(); ++t) {
    if (owner[t] < 0 || owner[t] >= size)
      throw InvalidArgument("mesh part: element " + std::to_string(t) + " has owner " + std::to_string(owner[t]) +
                            ", not in [0, " + std::to_string(size) + ")");
    ++counts[static_cast<size_t>(owner[t])];
  }
  for (int r = 0; r < size; ++r)
    if (counts[static_cast<size_t>(r)] == 0)
      throw InvalidArgument("mesh part: process " + std::to_string(r) + " of " + std::to_string(size) +
                            " owns no element");
  MeshPart part;
  part.rank = rank;
  part.size = size;
  part.sum = std::move(sum);
  part.owner = std::move(owner);
  part.assembled.assign(static_cast<size_t>(elements), 0);
  for (Index e = 0; e < elements; ++e)
    if (part.owns_element(e)) part.assembled[static_cast<size_t>(e)] = 1;
  const InteriorFacets facets = interior_facets(mesh);
  for (Index e = 0; e < facets.count(); ++e)
    if (part.owns_facet(facets, e)) {
      part.assembled[static_cast<size_t>(facets.left(e))] = 1;
      part.assembled[static_cast<size_t>(facets.right(e))] = 1;
    }
  for (Index e = 0; e < elements; ++e) {
    if (part.owns_element(e)) ++part.owned;
    else if (part.assembled[static_cast<size_t>(e)]) ++part.ghosts;
  }
  return part;
}

}  // namespace sqe
