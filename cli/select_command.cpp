// `sqe select MESH SPEC... --out FILE`: the vertices a region line of a handle file selects, as an
// explicit "index x y [z]" list that tools without regions can read. SPEC is one line of the
// handle-file grammar (docs/handles.md) given as arguments, or a whole handle file (--spec-file).
#include <sstream>

#include <fmt/format.h>

#include "command_run.h"
#include "sqe/errors.h"
#include "sqe/io/handle_regions.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"

namespace sqe::cli {
namespace {

/// `text` for a one-line comment: line ends and other control characters escaped as \n, \r,
/// \t or \xHH, so the file written stays a file its reader reads.
std::string one_line(const std::string& text) {
  std::string line;
  for (const char c : text) {
    if (c == '\n') line += "\\n";
    else if (c == '\r') line += "\\r";
    else if (c == '\t') line += "\\t";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) line += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    else line += c;
  }
  return line;
}

struct SelectRequest {
  std::string mesh_path, spec_file, out_path, report_path;
  std::vector<std::string> spec;
  bool triangulate = false;
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "select";
  static constexpr const char* summary = "write the vertices a handle region selects as an explicit list";
};

void bind_select_options(RunOptions& o, SelectRequest& r) {
  o.add("mesh", r.mesh_path, "rest mesh the region selects from", "MESH", true);
  o.add_list("spec", r.spec, "one region line, e.g. fixed box 0 0 0.1 1 (see docs/handles.md)");
  o.add("spec-file", r.spec_file, "a handle file (regions and explicit lines) instead of SPEC", "FILE");
  o.add("out", r.out_path, "explicit handle file to write: lines 'index x y [z]'", "FILE");
  o.add_report(r.report_path, "counts as JSON");
  o.add_flag("triangulate", r.triangulate, "fan-split convex polygons");
}

void select_vertices(SelectRequest& r, RunOptions& o) {
  if (r.mesh_path.empty()) throw UsageError("select needs a MESH argument");
  o.require("out");
  if (r.spec.empty() == r.spec_file.empty())
    throw UsageError("select needs a region SPEC (e.g. 'fixed box 0 0 1 1') or --spec-file FILE, not both");
  CommandRun run("select", o);
  std::vector<std::pair<std::string, std::string>> inputs = {{r.mesh_path, "mesh"}};
  if (!r.spec_file.empty()) inputs.push_back({r.spec_file, "--spec-file"});
  run.claim(inputs, "", "", r.report_path);
  run.name();
  run.outputs().add_output(r.out_path, "--out");  // a handle file: any name
  // A planar mesh stored with z = 0 selects with 'x y' coordinates.
  const Mesh mesh = planar_if_flat(run.read_mesh(r.mesh_path, r.triangulate));
  std::string spec_text;
  for (const std::string& word : r.spec) spec_text += (spec_text.empty() ? "" : " ") + word;
  HandleSet handles;
  if (r.spec_file.empty()) {
    std::istringstream in(spec_text);
    handles = parse_handles(in, "SPEC '" + spec_text + "'", mesh, mesh.dimension());
  } else {
    handles = read_handles(r.spec_file, mesh);
  }
  run.outputs().write(r.out_path, [&](std::ostream& out) {
    out << "# index x y" << (handles.positions.cols() == 3 ? " z" : "") << " (0-based), written by sqe select from "
        << one_line(r.spec_file.empty() ? "'" + spec_text + "'" : r.spec_file) << "\n";
    for (size_t h = 0; h < handles.vertices.size(); ++h) {
      out << handles.vertices[h];
      for (Index a = 0; a < handles.positions.cols(); ++a) out << " " << handles.positions(static_cast<Index>(h), a);
      out << "\n";
    }
  });
  Json report;
  report["command"] = "select";
  report["mesh"] = r.mesh_path;
  report["vertices"] = mesh.vertex_count();
  report["selected"] = handles.vertices.size();
  report["config"] = run.config();
  run.commit(r.report_path, report);
  fmt::print("{}: {} of {} vertices selected, written to {}\n", r.mesh_path, handles.vertices.size(),
             mesh.vertex_count(), r.out_path);
}

}  // namespace

// Without extras: CLI11 itself refuses what is neither an option nor a SPEC word.
std::unique_ptr<Command> add_select_command(CLI::App& program) { return declared_command(program, bind_select_options, select_vertices, false); }

}  // namespace sqe::cli
