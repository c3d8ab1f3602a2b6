#include "sqe/mesh_part.h"

#include <algorithm>
#include <string>

#include "sqe/errors.h"
#include "sqe/mesh_partition.h"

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
  std::vector<int> owner(static_cast<size_t>(elements));
  const Index base = elements / size, extra = elements % size;
  Index t = 0;
  for (int r = 0; r < size; ++r)
    for (Index k = 0; k < base + (r < extra ? 1 : 0); ++k) owner[static_cast<size_t>(t++)] = r;
  return mesh_part_of_owners(mesh, rank, size, std::move(owner), std::move(sum));
}

}  // namespace sqe
