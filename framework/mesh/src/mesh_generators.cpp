#include "sqe/mesh_generators.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <random>
#include <vector>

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

Mesh jittered_planar_grid(int nx, int ny, double width, double height, double amplitude, unsigned seed) {
  if (!(amplitude >= 0.0 && amplitude < 0.5))
    throw InvalidArgument("jittered_planar_grid needs an amplitude in [0, 0.5) cells, got " + std::to_string(amplitude));
  Mesh mesh = planar_grid(nx, ny, width, height);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-amplitude, amplitude);
  for (int j = 1; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      const Index v = j * (nx + 1) + i;
      mesh.vertices(v, 0) += jitter(rng) * width / nx;
      mesh.vertices(v, 1) += jitter(rng) * height / ny;
    }
  return mesh;
}

Mesh graded_planar_grid(int nx, int ny, double width, double height, double ratio) {
  if (!(ratio > 0.0)) throw InvalidArgument("graded_planar_grid needs a positive ratio, got " + std::to_string(ratio));
  Mesh mesh = planar_grid(nx, ny, width, height);
  if (ratio == 1.0) return mesh;
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    const int i = static_cast<int>(v % (nx + 1));
    mesh.vertices(v, 0) = width * (std::pow(ratio, i) - 1.0) / (std::pow(ratio, nx) - 1.0);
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

Mesh torus(int nu, int nv, double R, double r) {
  if (nu < 3 || nv < 3 || !(R > r) || !(r > 0)) throw InvalidArgument("torus needs nu, nv >= 3 and R > r > 0");
  Mesh m;
  m.vertices.resize(nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * M_PI * i / nu, b = 2 * M_PI * j / nv;
      m.vertices.row(i * nv + j) << (R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b);
    }
  m.elements.resize(2 * nu * nv, 3);
  Index t = 0;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const Index a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
      m.elements.row(t++) << a, b, c;
      m.elements.row(t++) << a, c, d;
    }
  return m;
}

Mesh uv_sphere(int rings, int segments, double radius) {
  if (rings < 2 || segments < 3 || !(radius > 0)) throw InvalidArgument("uv_sphere needs rings >= 2, segments >= 3");
  Mesh m;
  const int inner = rings - 1;
  m.vertices.resize(2 + inner * segments, 3);
  m.vertices.row(0) << 0, 0, radius;
  for (int i = 0; i < inner; ++i)
    for (int j = 0; j < segments; ++j) {
      const double theta = M_PI * (i + 1) / rings, phi = 2 * M_PI * j / segments;
      m.vertices.row(1 + i * segments + j) << radius * std::sin(theta) * std::cos(phi),
          radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta);
    }
  const Index south = 1 + inner * segments;
  m.vertices.row(south) << 0, 0, -radius;
  std::vector<std::array<Index, 3>> tris;
  auto ring = [&](int i, int j) { return 1 + i * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) tris.push_back({0, ring(0, j), ring(0, j + 1)});
  for (int i = 0; i + 1 < inner; ++i)
    for (int j = 0; j < segments; ++j) {
      tris.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      tris.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  for (int j = 0; j < segments; ++j) tris.push_back({south, ring(inner - 1, j + 1), ring(inner - 1, j)});
  m.elements.resize(static_cast<Index>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t) m.elements.row(static_cast<Index>(t)) << tris[t][0], tris[t][1], tris[t][2];
  return m;
}

Mesh curved_patch(int n, double curvature) {
  Mesh m = planar_grid(n, n, 2.0, 2.0);
  m.vertices.array() -= 1.0;
  m.vertices.conservativeResize(Eigen::NoChange, 3);
  for (Index v = 0; v < m.vertex_count(); ++v)
    m.vertices(v, 2) = curvature * (m.vertices(v, 0) * m.vertices(v, 0) + m.vertices(v, 1) * m.vertices(v, 1));
  return m;
}

}  // namespace sqe
