// libigl's whole LSCM run, as a libigl user writes the program `sqe parametrize --method lscm`
// is compared with (bench/program_table.py --libigl-run): read the mesh (igl::read_triangle_mesh),
// pin two far boundary vertices (sqe's default pins: a double sweep of farthest boundary
// vertices from the first of igl::boundary_loop's loop, placed at (0, 0) and (d, 0), d their 3D
// distance), igl::lscm (its defaults: Eigen's SimplicialLLT, one thread), write positions and
// UVs (igl::writeOBJ). Exit status 1 with a message when a step fails.
//   sqe_bench_libigl_lscm_run MESH OUT.obj
#include <igl/boundary_loop.h>
#include <igl/lscm.h>
#include <igl/read_triangle_mesh.h>
#include <igl/writeOBJ.h>

#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MESH OUT.obj\n", argv[0]);
    return 2;
  }
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  if (!igl::read_triangle_mesh(argv[1], V, F) || F.rows() == 0) {
    std::fprintf(stderr, "%s: cannot read a triangle mesh\n", argv[1]);
    return 1;
  }
  std::vector<int> boundary;
  igl::boundary_loop(F, boundary);
  if (boundary.empty()) {
    std::fprintf(stderr, "%s: no boundary\n", argv[1]);
    return 1;
  }
  auto farthest = [&](int from) {
    int best = from;
    double d = -1;
    for (int v : boundary) {
      const double dv = (V.row(v) - V.row(from)).norm();
      if (dv > d) {
        d = dv;
        best = v;
      }
    }
    return best;
  };
  const int a = farthest(boundary.front()), b = farthest(a);
  Eigen::VectorXi pins(2);
  pins << a, b;
  Eigen::MatrixXd pinned(2, 2);
  pinned << 0.0, 0.0, (V.row(a) - V.row(b)).norm(), 0.0;
  Eigen::MatrixXd uv;
  if (!igl::lscm(V, F, pins, pinned, uv)) {
    std::fprintf(stderr, "%s: igl::lscm failed\n", argv[1]);
    return 1;
  }
  if (!igl::writeOBJ(argv[2], V, F, Eigen::MatrixXd(), Eigen::MatrixXi(), uv, F)) {
    std::fprintf(stderr, "%s: cannot write\n", argv[2]);
    return 1;
  }
  return 0;
}
