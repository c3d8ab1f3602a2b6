#pragma once
// The disks the LSCM benches run on: the meshes named on the command line, each subdivided 1-to-4
// `levels` times, or without any the generated caps of about 160k and 640k triangles.
#include <string>

#include "sqe/sqe.h"

namespace sqe::bench {

/// Calls measure(name, mesh) for argv[first..argc) (name: the file's name, " Lk" for k levels),
/// or for "cap 283" and "cap 566" when no mesh is given.
template <class Measure>
void for_each_disk(int argc, char** argv, int first, int levels, Measure&& measure) {
  if (argc <= first) {
    for (int n : {283, 566}) measure("cap " + std::to_string(n), curved_patch(n, 0.3));
    return;
  }
  for (int i = first; i < argc; ++i) {
    Mesh surface = read_mesh(argv[i]).mesh;
    for (int l = 0; l < levels; ++l) surface = subdivide_triangles(surface);
    std::string name = argv[i];
    name = name.substr(name.find_last_of('/') + 1) + (levels ? " L" + std::to_string(levels) : "");
    measure(name, surface);
  }
}

}  // namespace sqe::bench
