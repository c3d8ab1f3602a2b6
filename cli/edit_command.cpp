// `sqe edit MESH`: the browser editor. Starts the local server of sqe::editor on 127.0.0.1,
// prints the page's URL (with its token) and serves until Ctrl-C or the page's Quit. Save on the
// page writes a handle file and a run file and runs `sqe deform --config` on them in this
// process, so the saved mesh is the program's own result for them.
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "command_run.h"
#include "sqe/cli.h"
#include "sqe/editor/editor_server.h"
#include "sqe/editor/editor_session.h"
#include "sqe/errors.h"

namespace sqe::cli {
namespace {

struct EditRequest {
  std::string mesh_path, handles_path, energy, solver = "auto", host = "127.0.0.1", save_folder = ".", save_name;
  double beta = 0;
  int port = 0;
  int steps_per_frame = 1;
  int threads = 0;
  bool triangulate = false;
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "edit";
  static constexpr const char* summary = "drag handles in a browser and watch the smoothed deformation (a local server)";
};

void bind_edit_options(RunOptions& o, EditRequest& r) {
  o.add("mesh", r.mesh_path, "rest mesh: planar, a surface in 3D, or tetrahedra (as sqe deform reads)", "MESH", true);
  o.add("handles", r.handles_path, "handle file to start from (regions and explicit lines; docs/handles.md)", "FILE");
  o.add("energy", r.energy, "a registered energy of the mesh's kind (asap planar, arap surfaces and tets when not given)", "NAME");
  o.add("beta", r.beta, "smoothness weight in [0, 1) to start with (a slider on the page)");
  o.add("solver", r.solver, "linear solver NAME[:key=value,...] (sqe solvers)", "NAME");
  o.add("steps-per-frame", r.steps_per_frame, "local/global energies: warm-started steps per drag update", {1, 1000});
  o.add("port", r.port, "port on 127.0.0.1 (0: a free one)", {0, 65535});
  o.add("host", r.host, "address to listen on (127.0.0.1: this machine only)", "ADDRESS");
  o.add("save-dir", r.save_folder, "folder Save writes to", "DIR");
  o.add("save-name", r.save_name, "file names of Save: NAME_handles.txt, NAME_run.json, NAME.obj|.vtk, NAME.glb, NAME.png (the mesh's stem + _edit when not given)", "NAME");
  o.add("threads", r.threads, "oneTBB threads, 0: all cores", {0, 1024});
  o.add_flag("triangulate", r.triangulate, "fan-split convex polygons");
}

/// `sqe deform --config RUN_FILE` in this process; throws Error when it fails.
void reproduce(const std::string& run_file) {
  std::vector<std::string> words = {"sqe", "deform", "--config", run_file};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  const int code = sqe::cli::run(static_cast<int>(argv.size()), argv.data());
  if (code != 0)
    throw Error(fmt::format("sqe deform --config {} failed (exit {}): its message is in the terminal", run_file, code));
}

void edit(EditRequest& r, RunOptions& o) {
  if (r.mesh_path.empty()) throw UsageError("edit needs a MESH argument");
  CommandRun run("edit", o);
  run.limit_threads(r.threads);
  const Mesh mesh = planar_if_flat(run.read_mesh(r.mesh_path, r.triangulate));
  run.validated();
  editor::EditorSettings settings;
  settings.energy = r.energy;
  settings.beta = r.beta;
  settings.solver = r.solver;
  settings.steps_per_frame = r.steps_per_frame;
  editor::EditorSession session(mesh, settings);
  if (!r.handles_path.empty())
    for (editor::HandleGroup& g : editor::read_groups(r.handles_path, session.rest())) session.add_group(std::move(g));

  editor::EditorServerOptions options;
  options.host = r.host;
  options.port = r.port;
  options.mesh_path = r.mesh_path;
  options.save_folder = r.save_folder;
  options.save_name = r.save_name.empty() ? std::filesystem::path(r.mesh_path).stem().string() + "_edit" : r.save_name;
  if (!std::filesystem::is_directory(options.save_folder))
    throw InvalidArgument("--save-dir " + options.save_folder + " is not a folder");
  options.reproduce = reproduce;
  editor::EditorServer server(session, options);
  fmt::print("sqe edit: {} ({}, {} vertices, {} elements, energy {})\n  open {}\n  (Ctrl-C or Quit on the page ends it)\n",
             r.mesh_path, to_string(session.kind()), mesh.vertex_count(), mesh.element_count(), session.energy(),
             server.url());
  std::fflush(stdout);
  server.run();
}

}  // namespace

std::unique_ptr<Command> add_edit_command(CLI::App& program) { return declared_command(program, bind_edit_options, edit, false); }

}  // namespace sqe::cli
