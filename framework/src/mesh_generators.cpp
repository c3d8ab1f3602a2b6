#include "sqe/mesh_generators.h"

#include <Eigen/Geometry>

#include <array>

#include "sqe/errors.h"

namespace sqe {

Mesh planar_grid(int nx, int ny, double width, double height) {
  if (nx < 1 || ny < 1 || !(width > 0) || !(height > 0)) throw InvalidArgument("planar_grid needs nx, ny >= 1 and positive size");
  Mesh mesh;
  mesh.vertices.resize((nx + 1) * (ny + 1), 2);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) mesh.vertices.row(j * (nx + 1) + i) << width * i / nx, height * j / ny;
  mesh.elements.resize(2 * nx * ny, 3);
  Index t = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Index a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      if ((i + j) % 2 == 0) {
        mesh.elements.row(t++) << a, b, d;
        mesh.elements.row(t++) << a, d, c;
      } else {
        mesh.elements.row(t++) << a, b, c;
        mesh.elements.row(t++) << b, d, c;
      }
    }
  return mesh;
}

Mesh tet_box(int nx, int ny, int nz, double sx, double sy, double sz) {
  if (nx < 1 || ny < 1 || nz < 1 || !(sx > 0) || !(sy > 0) || !(sz > 0))
    throw InvalidArgument("tet_box needs nx, ny, nz >= 1 and positive size");
  Mesh mesh;
  auto id = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
  mesh.vertices.resize((nx + 1) * (ny + 1) * (nz + 1), 3);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) mesh.vertices.row(id(i, j, k)) << sx * i / nx, sy * j / ny, sz * k / nz;
  // Kuhn: one tet per monotone path from corner 000 to corner 111, consistent across cubes.
  static const std::array<std::array<int, 3>, 6> axis_orders = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  mesh.elements.resize(6 * nx * ny * nz, 4);
  Index t = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& order : axis_orders) {
          std::array<int, 3> p{i, j, k};
          std::array<Index, 4> tet;
          tet[0] = id(p[0], p[1], p[2]);
          for (int s = 0; s < 3; ++s) {
            ++p[order[s]];
            tet[s + 1] = id(p[0], p[1], p[2]);
          }
          Eigen::Vector3d q[4];
          for (int a = 0; a < 4; ++a) q[a] = mesh.vertices.row(tet[a]).transpose();
          if (signed_volume(q[0], q[1], q[2], q[3]) < 0) std::swap(tet[2], tet[3]);
          mesh.elements.row(t++) << tet[0], tet[1], tet[2], tet[3];
        }
  return mesh;
}

}  // namespace sqe
