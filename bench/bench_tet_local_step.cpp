// The volume ARAP local step on a generated tet box (96 000 tets, a twisted state): the
// per-tet fit of before (closest_rotation_3d, one tet at a time) against the batched one
// (closest_rotations_3d, 16 tets a batch) on one thread, and assemble_target (the local step
// as the iteration runs it) on 1 and 2 threads. Interleaved rounds, medians; ns per tet.
//   sqe_bench_tet_local_step [rounds=9] [nx=40]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sqe/assembly.h"
#include "sqe/energies/volume_arap.h"
#include "sqe/mesh_generators.h"
#include "sqe/parallelism.h"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class Work>
double seconds_of(const Work& work) {
  const auto start = Clock::now();
  work();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sqe;
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 9;
  const int nx = argc > 2 ? std::atoi(argv[2]) : 40;
  const Mesh box = tet_box(nx, nx / 2, nx / 2, 2.0, 1.0, 1.0);
  Eigen::MatrixXd state = box.vertices;
  for (Index v = 0; v < box.vertex_count(); ++v) {  // a twist about the long axis with some shear
    const double x = box.vertices(v, 0), y = box.vertices(v, 1) - 0.5, z = box.vertices(v, 2) - 0.5, a = 0.8 * x;
    state.row(v) << x + 0.1 * y * z, 0.5 + std::cos(a) * y - std::sin(a) * z, 0.5 + std::sin(a) * y + std::cos(a) * z;
  }
  const VolumeArapEnergy energy(box);
  const Index tets = box.element_count();
  std::vector<Eigen::Matrix3d> R(static_cast<size_t>(tets));
  std::vector<double> single, batched, one_thread, two_threads;
  double sink = 0;
  for (int r = 0; r < rounds; ++r) {
    single.push_back(seconds_of([&] {
      for (Index t = 0; t < tets; ++t)
        R[static_cast<size_t>(t)] = closest_rotation_3d(tet_deformation_gradient(box, energy.gradients(), t, state));
    }));
    sink += R[0](0, 0);
    batched.push_back(seconds_of([&] {
      Eigen::Matrix3d F[16];
      for (Index start = 0; start < tets; start += 16) {
        const Index count = std::min<Index>(16, tets - start);
        for (Index k = 0; k < count; ++k) F[k] = tet_deformation_gradient(box, energy.gradients(), start + k, state);
        closest_rotations_3d(F, &R[static_cast<size_t>(start)], count);
      }
    }));
    sink += R[0](0, 0);
    {
      const ThreadLimit one(1);
      one_thread.push_back(seconds_of([&] { sink += assemble_target(energy, state)(0, 0); }));
    }
    {
      const ThreadLimit two(2);
      two_threads.push_back(seconds_of([&] { sink += assemble_target(energy, state)(0, 0); }));
    }
  }
  const double ns = 1e9 / static_cast<double>(tets);
  std::printf("%lld tets, %d rounds (checksum %.3g)\n", static_cast<long long>(tets), rounds, sink);
  std::printf("fit, one tet at a time (closest_rotation_3d): %.1f ns/tet\n", median(single) * ns);
  std::printf("fit, batches of 16 (closest_rotations_3d):    %.1f ns/tet\n", median(batched) * ns);
  std::printf("assemble_target, 1 thread:  %.1f ns/tet\n", median(one_thread) * ns);
  std::printf("assemble_target, 2 threads: %.1f ns/tet  (1 / 2 threads: %.2f)\n", median(two_threads) * ns,
              median(one_thread) / median(two_threads));
  std::vector<double> ratio(single.size());
  for (size_t k = 0; k < ratio.size(); ++k) ratio[k] = batched[k] / single[k];
  std::printf("batched / one at a time, median of per-round ratios: %.3f\n", median(ratio));
  return 0;
}
