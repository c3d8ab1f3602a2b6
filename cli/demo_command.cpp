// `sqe demo`: the README's main job. A planar bar the project generates itself, bent by four
// point handles, deformed with ASAP for beta in {0, 0.2, 0.4}; writes meshes and reports and
// prints a table.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "deform_command.h"
#include "sqe/io/handles_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/io/mesh_io.h"

namespace sqe::cli {

int demo_command(const std::vector<std::string>& args) {
  const Arguments a(args, {"out-dir", "solver", "threads", "energy"}, {});
  if (!a.positionals().empty()) throw UsageError("demo takes no positional arguments");
  const std::string dir = a.get("out-dir", "sqe-demo");
  std::filesystem::create_directories(dir);

  // An 8 x 1 bar, 48 x 6 cells: the left end's corners stay, the right end's corners turn the
  // end by 90 degrees and lift it, and the middle of the bottom edge is pulled down: plain
  // energies concentrate distortion (and, for LARAP and ARAP, fold triangles) at that handle.
  const int nx = 48, ny = 6;
  const Mesh bar = planar_grid(nx, ny, 8.0, 1.0);
  const std::string mesh_path = dir + "/bar.obj", handles_path = dir + "/bar_handles.txt";
  write_obj(mesh_path, bar);
  HandleSet handles;
  handles.vertices = {0, ny * (nx + 1), nx, ny * (nx + 1) + nx, ny * (nx + 1) + nx / 2};
  handles.positions.resize(5, 2);
  handles.positions << 0.0, 0.0,  //
      0.0, 1.0,                   //
      6.0, 3.2,                   //
      5.0, 3.6,                   //
      4.0, -0.6;
  write_handles(handles_path, handles);

  std::printf("sqe demo: %s bar, %d vertices, %d triangles, 5 handles\n", a.get("energy", "asap").c_str(),
              static_cast<int>(bar.vertex_count()), static_cast<int>(bar.element_count()));
  std::printf("%-6s %12s %12s %6s %10s %10s  %s\n", "beta", "E_P", "E_R", "flips", "iso. max", "time [s]", "output");
  std::vector<std::string> outputs;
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
    std::printf("%-6.1f %12.6g %12.6g %6ld %10.4g %10.4f  %s\n", beta, outcome.integral_energy, outcome.variation_energy,
                outcome.flips, outcome.isometric_max, outcome.total_seconds, request.out_path.c_str());
    outputs.push_back(request.out_path);
  }
  // One figure of the three results (sqe render).
  std::vector<std::string> render = {dir + "/bar.png", "--rest", mesh_path, "--handles", handles_path,
                                     "--titles", "beta = 0,beta = 0.2,beta = 0.4", "--energy", a.get("energy", "asap")};
  if (render.back() == "poisson") render.back() = "asap";
  render.insert(render.end(), outputs.begin(), outputs.end());
  return render_command(render);
}

}  // namespace sqe::cli
