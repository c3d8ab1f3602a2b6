// `sqe flow MESH --paths FILE --out-dir DIR`: continuous deformation (AKAP, sec. 5.4) of a planar
// triangle mesh or a tet mesh whose handles follow paths; frames, final shape, a ParaView .pvd
// collection and a report with one entry per step, all written at the end or not at all.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "beta_normalization_option.h"
#include "choices.h"
#include "command_run.h"
#include "progress.h"
#include "sqe/apps/continuous_deformation.h"
#include "sqe/errors.h"
#include "figure_options.h"
#include "sqe/render/render.h"
#include "sqe/io/handle_paths_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/io/vtk_collection.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"

namespace sqe::cli {
namespace {

struct FlowRequest {
  std::string mesh_path;
  std::string paths_path;
  std::string out_dir;
  std::string energy = "akap";
  std::string integrator = "rk4";
  int steps = 10;
  int frames = 0;  // 0: one per step
  bool png = false;  // DIR/flow.png: the rest shape and four frames
  FigureRequest figure = FigureRequest::seen_from("30,20");  // --png's size, font, clipping, camera
  double beta = 0.0;
  bool scale_invariant = false;  // alias of beta_normalization = "scale"
  std::string beta_normalization;  // empty: paper (scale with scale_invariant)
  std::string solver = "auto";
  int threads = 0;
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "flow";
  static constexpr const char* summary = "continuous deformation (AKAP) along handle paths";
};

void bind_flow_options(RunOptions& o, FlowRequest& r) {
  o.add("mesh", r.mesh_path, "rest mesh: planar triangles (.obj .off .ply .mesh) or tets (.mesh .node/.ele)", "MESH",
        true);
  o.add("paths", r.paths_path, "handle paths: lines 'time index x y [z]' and 'rigid VERTICES angle A ...'", "FILE");
  o.add("out-dir", r.out_dir, "folder of the frames, final shape, flow.pvd and report.json (created if missing)",
        "DIR");
  o.add("energy", r.energy, "velocity energy", choices<FlowEnergy>());
  o.add("integrator", r.integrator, "time integrator", choices<FlowIntegrator>());
  o.add("steps", r.steps, "time steps over s in [0, 1]", {1, kMaxCount});
  o.add("frames", r.frames, "frames written besides the rest shape, at most --steps (0: one per step)", {0, kMaxCount});
  o.add_flag("png", r.png, "write DIR/flow.png: the rest shape and the frames at s = 1/4, 1/2, 3/4, 1, coloured by "
             "isometric distortion (tets: the boundary, shaded); one camera and zoom for all five");
  bind_figure_options(o, r.figure, "--png");
  o.add("beta", r.beta, "smoothness weight in [0, 1)");
  o.add_flag("scale-invariant", r.scale_invariant, "scale-invariant smoothing norm (= --beta-normalization scale)");
  o.add("beta-normalization", r.beta_normalization, kBetaNormalizationHelp, choices<BetaNormalization>());
  o.add("solver", r.solver, solver_help(), "NAME[:key=value,...]");
  o.add("threads", r.threads, "oneTBB threads, 0: all cores (results are bit-identical for any count)", {0, kMaxCount});
}

/// The steps after which a frame is written: ceil(j N / K) for j = 1..K (K distinct steps, the
/// last one N).
std::set<int> frame_steps(int steps, int frames) {
  std::set<int> chosen;
  for (int j = 1; j <= frames; ++j) chosen.insert(static_cast<int>((static_cast<long long>(j) * steps + frames - 1) / frames));
  return chosen;
}

/// Frames of an earlier flow into `dir` that this one does not write again (it was longer, wrote
/// other steps, or other file types): the frames its flow.pvd lists, with their .obj/.vtk twins,
/// other than `written` (file names). They are removed as part of the commit, so the folder holds
/// one run's frames. Only names of the form frame_NNNN are taken from the old file.
void remove_stale_frames(OutputFiles& outputs, const std::string& dir, const std::set<std::string>& written) {
  const std::filesystem::path pvd = std::filesystem::path(dir) / "flow.pvd";
  std::error_code error;
  if (!std::filesystem::is_regular_file(pvd, error) || std::filesystem::file_size(pvd, error) > (64u << 20)) return;
  std::ifstream in(pvd);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::regex entry("file=\"(frame_[0-9]{4,})\\.vtu\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it)
    for (const char* ext : {".vtu", ".obj", ".vtk"}) {
      const std::string name = (*it)[1].str() + ext;
      const std::filesystem::path frame = std::filesystem::path(dir) / name;
      if (!written.count(name) && std::filesystem::is_regular_file(frame, error))
        outputs.remove_at_commit(frame.string(), "frame of an earlier run");
    }
}

Json step_json(const FlowStep& s) {
  return Json{{"step", s.step},
              {"time", s.time},
              {"E", s.energy},
              {"E_P", s.integral_energy},
              {"E_R", s.variation_energy},
              {"flips", s.flips},
              {"isometric", summary_json(s.isometric)},
              {"analyses", s.analyses},
              {"factorizations", s.factorizations},
              {"seconds", s.seconds}};
}

/// The mesh of a flow: planar triangles or tets, read and validated.
Mesh read_flow_mesh(CommandRun& run, const FlowRequest& r) {
  Mesh read = run.read_mesh(r.mesh_path, false);
  if (read.is_tetrahedral()) return read;
  try {
    return to_planar(read);
  } catch (const MeshError&) {
    throw MeshError(r.mesh_path + ": the flow needs a planar triangle mesh or a tet mesh, not a surface in 3D");
  }
}

void run_flow(FlowRequest& r, RunOptions& o) {
  if (r.mesh_path.empty()) throw UsageError("flow needs exactly one MESH argument");
  o.require("paths");
  o.require("out-dir");
  CommandRun run("flow", o);
  run.limit_threads(r.threads);
  FlowOptions options;
  options.energy = parse_name<FlowEnergy>(r.energy);
  options.integrator = parse_name<FlowIntegrator>(r.integrator);
  if (r.frames > r.steps) throw UsageError("--frames must be in [0, --steps]");
  if (r.frames == 0) r.frames = r.steps;
  options.steps = r.steps;
  options.norm = CommandRun::norm(r.beta, r.beta_normalization, r.scale_invariant);
  options.solver = run.solver(r.solver);

  // The folder is made now (its outputs' temporaries live in it); the run removes it again if it
  // fails.
  OutputFiles& outputs = run.outputs();
  outputs.add_folder(r.out_dir, "--out-dir");
  const Mesh mesh = read_flow_mesh(run, r);
  const bool tets = mesh.is_tetrahedral();
  const HandlePaths paths = read_handle_paths(r.paths_path, mesh);
  run.validated();
  options.norm.part = run.mesh_part(mesh);

  // Every output is claimed before the flow runs.
  const std::string frame_ext = tets ? ".vtk" : ".obj";
  const std::set<int> frame_at = frame_steps(r.steps, r.frames);
  auto in_dir = [&](const std::string& name) { return (std::filesystem::path(r.out_dir) / name).string(); };
  auto frame_name = [](int step) { return fmt::format("frame_{:04d}", step); };
  outputs.add_input(r.mesh_path, "mesh");
  outputs.add_input(r.paths_path, "--paths");
  run.name();
  std::vector<int> written{0};
  written.insert(written.end(), frame_at.begin(), frame_at.end());
  std::set<std::string> frame_files;
  for (int step : written) {
    for (const std::string& ext : {frame_ext, std::string(".vtu")}) {
      frame_files.insert(frame_name(step) + ext);
      outputs.add_output(in_dir(frame_name(step) + ext), "--out-dir");
    }
  }
  remove_stale_frames(outputs, r.out_dir, frame_files);
  const std::string final_path = in_dir(std::string("final") + frame_ext);
  outputs.add_output(final_path, "--out-dir");
  outputs.add_output(in_dir("flow.pvd"), "--out-dir");
  outputs.add_output(in_dir("report.json"), "--out-dir");
  if (r.png) {
    outputs.add_output(in_dir("flow.png"), "--png");
    check_figure_size(in_dir("flow.png"), 5, render_options(r.figure));  // before any work
    if (tets) o.refuse("rest-outline", "to a tet mesh (the outline is for planar figures)");
  } else {
    refuse_figure_options(o, "without --png");
  }
  // The figure's frames: s = 1/4, 1/2, 3/4, 1 (the nearest step at or after each).
  std::set<int> pictured;
  for (int k = 1; k <= 4; ++k) pictured.insert(std::max(1, (k * r.steps + 3) / 4));
  std::vector<RenderPanel> panels;
  auto picture = [&](double time, const Eigen::MatrixXd& x) {
    Mesh frame = mesh;
    frame.vertices = x;
    const ShapeQuality q = shape_quality(mesh, x);
    panels.push_back(element_panel(fmt::format("s = {:.2f}", time), frame, q.isometric,
                                   tets ? std::vector<Index>() : q.flipped));
    if (r.figure.rest_outline && time > 0) panels.back().rest_outline = mesh.vertices;
  };
  if (r.png) picture(0.0, mesh.vertices);

  std::vector<std::pair<double, std::string>> collection;
  auto write_frame = [&](int step, double time, const Eigen::MatrixXd& x) {
    Mesh frame = mesh;
    frame.vertices = x;
    const ShapeQuality q = shape_quality(mesh, x);
    const std::vector<ElementField> fields{{"isometric", q.isometric},
                                           {"flipped", flipped_field(q.flipped, mesh.element_count())}};
    const std::vector<PointField> displacement{displacement_field(mesh, x)};
    write_mesh(outputs, in_dir(frame_name(step) + frame_ext), frame, fields, UnstorableUv::drop, displacement);
    write_mesh(outputs, in_dir(frame_name(step) + ".vtu"), frame, fields, UnstorableUv::drop, displacement);
    collection.emplace_back(time, frame_name(step) + ".vtu");
  };
  write_frame(0, 0.0, mesh.vertices);
  auto progress = iteration_progress("flow", r.steps);
  options.on_step = [&](const FlowStep& s, const Eigen::MatrixXd& x) {
    progress(s.step, s.energy);
    spdlog::debug("flow step {}/{}: s={:g} E={:g} flips={} isometric max={:g} factorizations={}", s.step, r.steps,
                  s.time, s.energy, s.flips, s.isometric.max, s.factorizations);
    if (frame_at.count(s.step)) write_frame(s.step, s.time, x);
    if (r.png && pictured.count(s.step)) picture(s.time, x);
  };
  const FlowResult result = continuous_deformation(mesh, paths, options);  // the solve
  end_terminal_progress();

  run.begin_writing();
  Mesh final_mesh = mesh;
  final_mesh.vertices = result.positions;
  write_mesh(outputs, final_path, final_mesh,
             {{"isometric", result.quality.isometric}, {"flipped", flipped_field(result.quality.flipped, mesh.element_count())}},
             UnstorableUv::drop, {displacement_field(mesh, result.positions)});
  write_pvd(outputs, in_dir("flow.pvd"), collection);
  if (r.png) {
    RenderOptions render = render_options(r.figure);
    render.colorbar_label = "isometric distortion";
    render.low = 1.0;
    render_panels(outputs, in_dir("flow.png"), panels, render);
  }
  run.end_writing();

  Json report;
  report["command"] = "flow";
  report["mesh"] = r.mesh_path;
  report["element_type"] = tets ? "tetrahedra" : "triangles";
  report["vertices"] = mesh.vertex_count();
  report["elements"] = mesh.element_count();
  report["energy"] = r.energy;
  report["beta"] = r.beta;
  report["beta_normalization"] = to_string(options.norm.normalization);
  report["scale_invariant"] = options.norm.normalization == BetaNormalization::scale;
  report["integrator"] = r.integrator;
  report["steps"] = r.steps;
  report["handles"] = paths.handle_vertices().size();
  report["solver"] = r.solver;
  report["analyses"] = result.analyses;
  report["factorizations"] = result.factorizations;
  report["max_handle_error"] = result.max_handle_error;
  report["flips"] = result.quality.flipped.size();
  report["isometric"] = summary_json(result.quality.isometric_summary);
  Json steps = Json::array();
  for (const FlowStep& s : result.steps) steps.push_back(step_json(s));
  report["per_step"] = steps;
  Json frames = Json::array();
  for (const auto& [time, file] : collection) frames.push_back(Json{{"time", time}, {"file", file}});
  report["frames"] = frames;
  report["final"] = final_path;
  report["threads"] = active_thread_count();
  report["timings"] = Json{{"read", run.read_seconds()}, {"validate", run.validate_seconds()}, {"flow", result.seconds},
                           {"write", run.write_seconds()}, {"total", run.elapsed()}};
  report["config"] = run.config();
  run.commit(in_dir("report.json"), report);

  if (prints_summary()) {
    fmt::print("{} flow {} steps={} beta={}: flips={} isometric max={:g} analyses={} factorizations={} -> {}{}\n",
               r.energy, r.integrator, r.steps, r.beta, result.quality.flipped.size(),
               result.quality.isometric_summary.max, result.analyses, result.factorizations, r.out_dir,
               result_warning(result.quality.flipped.size(), mesh.element_count(),
                              std::isfinite(result.quality.isometric_summary.max), true));
  }
}

}  // namespace

std::unique_ptr<Command> add_flow_command(CLI::App& program) { return declared_command(program, bind_flow_options, run_flow); }

}  // namespace sqe::cli
