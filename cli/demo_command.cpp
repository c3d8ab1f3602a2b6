// `sqe demo`: the README's main job. A planar bar the project generates itself, bent by four
// point handles, deformed with ASAP for beta in {0, 0.2, 0.4}; writes meshes and reports and
// prints a table.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "deform_command.h"
#include "sqe/handles_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/mesh_io.h"

namespace sqe::cli {

int demo_command(const std::vector<std::string>& args) {
  const Arguments a(args, {"out-dir", "solver", "threads", "energy"}, {});
  if (!a.positionals().empty()) throw UsageError("demo takes no positional arguments");
  const std::string dir = a.get("out-dir", "sqe-demo");
  std::filesystem::create_directories(dir);

  // An 8 x 1 bar, 64 x 8 cells; the left end's corners stay, the right end's corners turn the
  // end by 90 degrees and lift it: a bend that plain ASAP resolves with folds near the handles.
  const int nx = 64, ny = 8;
  const Mesh bar = planar_grid(nx, ny, 8.0, 1.0);
  const std::string mesh_path = dir + "/bar.obj", handles_path = dir + "/bar_handles.txt";
  write_obj(mesh_path, bar);
  HandleSet handles;
  handles.vertices = {0, ny * (nx + 1), nx, ny * (nx + 1) + nx};
  handles.positions.resize(4, 2);
  handles.positions << 0.0, 0.0,  //
      0.0, 1.0,                   //
      5.5, 4.5,                   //
      4.5, 4.5;
  write_handles(handles_path, handles);

  std::printf("sqe demo: %s bar, %d vertices, %d triangles, 4 handles\n", a.get("energy", "asap").c_str(),
              static_cast<int>(bar.vertex_count()), static_cast<int>(bar.element_count()));
  std::printf("%-6s %14s %14s %6s %10s  %s\n", "beta", "E_P", "E_R", "flips", "time [s]", "output");
  for (const double beta : {0.0, 0.2, 0.4}) {
    char name[64];
    std::snprintf(name, sizeof name, "bar_beta%.1f", beta);
    DeformRequest request;
    request.mesh_path = mesh_path;
    request.handles_path = handles_path;
    request.energy = a.get("energy", "asap");
    request.beta = beta;
    request.out_path = dir + "/" + name + ".obj";
    request.report_path = dir + "/" + name + ".json";
    request.solver = a.get("solver", "auto");
    request.threads = a.get_int("threads", 0);
    const DeformOutcome outcome = run_deform(request);
    std::printf("%-6.1f %14.6g %14.6g %6ld %10.4f  %s\n", beta, outcome.integral_energy, outcome.variation_energy,
                outcome.flips, outcome.total_seconds, request.out_path.c_str());
  }
  return 0;
}

}  // namespace sqe::cli
