// The library call `sqe parametrize --method lscm` makes, timed alone: the mesh read with
// read_mesh (planar meshes put in z = 0, as the program does), then parametrize() with the
// default options. One run per process, so that bench/program_table.py can interleave it with
// the program's runs; prints one JSON line with the seconds of each part.
//   sqe_bench_parametrize_call MESH [threads]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sqe/sqe.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [threads]\n", argv[0]);
    return 2;
  }
  const sqe::ThreadLimit threads(argc > 2 ? std::atoi(argv[2]) : 0);
  try {
    auto start = Clock::now();
    sqe::Mesh mesh = sqe::read_mesh(argv[1]).mesh;
    if (mesh.dimension() == 2) {
      mesh.vertices.conservativeResize(Eigen::NoChange, 3);
      mesh.vertices.col(2).setZero();
    }
    const double read = since(start);
    sqe::ParametrizeOptions options;
    options.method = sqe::ParametrizeMethod::lscm;
    start = Clock::now();
    const sqe::ParametrizeResult result = sqe::parametrize(mesh, nullptr, options);
    const double call = since(start);
    std::printf("{\"read\": %.9f, \"parametrize\": %.9f, \"assembly\": %.9f, \"factorization\": %.9f, \"solve\": %.9f, "
                "\"flipped\": %zu}\n",
                read, call, result.times.assembly, result.times.factorization, result.times.solve, result.flipped.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
