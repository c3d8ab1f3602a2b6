#include "sqe/mesh_part.h"

#include <algorithm>
#include <string>

#include "sqe/errors.h"

namespace sqe {

double MeshPart::summed(double value) const {
  if (size > 1) sum(&value, 1);
  return value;
}

void MeshPart::sum_in_place(std::vector<double>& values) const {
  if (size > 1) sum(values.data(), values.size());
}

MeshPart contiguous_mesh_part(const Mesh& mesh, int rank, int size, ProcessSum sum) {
  const Index elements = mesh.element_count();
  if (size < 1 || rank < 0 || rank >= size)
    throw InvalidArgument("mesh part: rank " + std::to_string(rank) + " of " + std::to_string(size) + " processes");
  if (size > elements)
    throw InvalidArgument("mesh part: " + std::to_string(size) + " processes for " + std::to_string(elements) +
                          " elements: at least one element per process");
  if (size > 1 && !sum) throw InvalidArgument("mesh part: no sum over the processes");
  MeshPart part;
  part.rank = rank;
  part.size = size;
  part.sum = std::move(sum);
  part.owner.resize(static_cast<size_t>(elements));
  const Index base = elements / size, extra = elements % size;
  Index t = 0;
  for (int r = 0; r < size; ++r)
    for (Index k = 0; k < base + (r < extra ? 1 : 0); ++k) part.owner[static_cast<size_t>(t++)] = r;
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
