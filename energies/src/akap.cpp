#include "sqe/energies/akap.h"

#include <cmath>
#include <string>

#include "sqe/errors.h"

namespace sqe {
namespace {

/// The rest mesh with its vertices replaced by `shape` (empty: the rest positions).
Mesh current_shape(const Mesh& rest, const Eigen::MatrixXd& shape, int dimension) {
  if (rest.dimension() != dimension || rest.simplex_size() != dimension + 1)
    throw MeshError(std::string("AKAP ") + (dimension == 2 ? "on triangles needs a planar triangle mesh"
                                                           : "on tets needs a tetrahedral mesh"));
  Mesh current;
  current.elements = rest.elements;
  current.vertices = shape.size() == 0 ? rest.vertices : shape;
  if (current.vertices.rows() != rest.vertex_count() || current.vertices.cols() != dimension)
    throw MeshError("AKAP: the shape is " + std::to_string(shape.rows()) + " x " + std::to_string(shape.cols()) +
                    ", the mesh needs " + std::to_string(rest.vertex_count()) + " x " + std::to_string(dimension));
  if (!current.vertices.allFinite()) throw MeshError("AKAP: the shape has NaN or Inf positions");
  return current;
}

}  // namespace

template <int M>
AkapEnergy<M>::AkapEnergy(Mesh rest, const Eigen::MatrixXd& shape)
    : Base(std::move(rest)), shape_(current_shape(this->mesh_, shape, M).vertices) {
  Mesh current;
  current.vertices = shape_;
  current.elements = this->mesh_.elements;
  gradients_ = ElementGradients(current);
  for (Index t = 0; t < current.element_count(); ++t)
    if (!gradients_.template fixed<M, M + 1>(t).allFinite())
      throw MeshError("AKAP: element " + std::to_string(t) + " is degenerate in the current shape (zero " +
                      (M == 2 ? "area" : "volume") + ")");
}

template class AkapEnergy<2>;
template class AkapEnergy<3>;

std::unique_ptr<Energy> make_akap_energy(const Mesh& rest, const Eigen::MatrixXd& shape) {
  if (rest.is_tetrahedral()) return std::make_unique<TetAkapEnergy>(rest, shape);
  if (rest.is_planar()) return std::make_unique<PlanarAkapEnergy>(rest, shape);
  throw MeshError("AKAP needs a planar triangle mesh or a tetrahedral mesh, not a surface in 3D");
}

}  // namespace sqe
