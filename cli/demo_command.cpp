// `sqe demo`: the README's main job. A planar bar the project generates itself, bent by four
// point handles, deformed for beta in {0, 0.2, 0.4}; writes meshes, reports (each a run file of
// `sqe deform`) and a figure, and prints a table.
#include <filesystem>

#include <fmt/format.h>

#include "choices.h"
#include "command_run.h"
#include "deform_command.h"
#include "render_command.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"

namespace sqe::cli {
namespace {

struct DemoRequest {
  std::string dir = "sqe-demo";
  std::string energy = "asap";
  std::string solver = "auto";
  int threads = 0;
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "demo";
  static constexpr const char* summary = "deform a generated bar for three betas and draw the results";
};

void bind_demo_options(RunOptions& o, DemoRequest& r) {
  o.add("out-dir", r.dir, "folder for the meshes, reports and figure", "DIR");
  o.add("energy", r.energy, "planar energy", energy_choices(MeshKind::planar));
  o.add("solver", r.solver, solver_help(), "NAME[:key=value,...]");
  o.add("threads", r.threads, "oneTBB threads, 0: all cores", {0, kMaxCount});
}

void run_demo(DemoRequest& r, RunOptions&) {
  OutputFiles folder;  // a failed demo removes the folder it made
  folder.add_folder(r.dir, "--out-dir");
  // An 8 x 1 bar, 48 x 6 cells: the left end's corners stay, the right end's corners turn the
  // end by 90 degrees and lift it, and the middle of the bottom edge is pulled down: plain
  // energies concentrate distortion (and, for LARAP and ARAP, fold triangles) at that handle.
  const int nx = 48, ny = 6;
  const Mesh bar = planar_grid(nx, ny, 8.0, 1.0);
  const std::string mesh_path = r.dir + "/bar.obj", handles_path = r.dir + "/bar_handles.txt";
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

  fmt::print("sqe demo: {} bar, {} vertices, {} triangles, 5 handles\n", r.energy, bar.vertex_count(),
             bar.element_count());
  fmt::print("{:<6} {:>12} {:>12} {:>6} {:>10} {:>10}  {}\n", "beta", "E_P", "E_R", "flips", "iso. max", "time [s]",
             "output");
  RenderRequest figure;
  figure.out_path = r.dir + "/bar.png";
  figure.rest_path = mesh_path;
  figure.handles_path = handles_path;
  figure.titles = "beta = 0,beta = 0.2,beta = 0.4";
  // render colours per triangle: a per-vertex energy's figure shows the asap density
  const bool per_element = find_energy(parse_energy_choice(r.energy).name, MeshKind::planar).discretisation ==
                           Discretisation::per_element;
  figure.energy = per_element ? r.energy : "asap";
  for (const double beta : {0.0, 0.2, 0.4}) {
    const std::string name = fmt::format("bar_beta{:.1f}", beta);
    DeformRequest request;
    RunOptions run;  // built in code: its config() makes each report a run file
    bind_deform_options(run, request);
    request.mesh_path = mesh_path;
    request.handles_path = handles_path;
    request.energy = r.energy;
    request.beta = beta;
    request.out_path = r.dir + "/" + name + ".obj";
    request.report_path = r.dir + "/" + name + ".json";
    request.solver = r.solver;
    request.threads = r.threads;
    const DeformOutcome outcome = run_deform(request, run);
    fmt::print("{:<6.1f} {:>12.6g} {:>12.6g} {:>6} {:>10.4g} {:>10.4f}  {}\n", beta, outcome.integral_energy,
               outcome.variation_energy, outcome.flips, outcome.isometric_max, outcome.total_seconds,
               request.out_path);
    figure.result_paths.push_back(request.out_path);
  }
  fmt::print("{}\n", render_results(figure));
}

}  // namespace

std::unique_ptr<Command> add_demo_command(CLI::App& program) { return declared_command(program, bind_demo_options, run_demo); }

}  // namespace sqe::cli
