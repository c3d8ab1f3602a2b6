// `sqe select MESH SPEC... --out FILE`: the vertices a region line of a handle file selects, as an
// explicit "index x y [z]" list that tools without regions can read. SPEC is one line of the
// handle-file grammar (docs/handles.md) given as arguments, or a whole handle file (--spec-file).
#include <sstream>

#include <fmt/format.h>

#include "commands.h"
#include "input_mesh.h"
#include "report.h"
#include "run_options.h"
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
};

class SelectCommand : public Command {
 public:
  explicit SelectCommand(CLI::App& program)
      : app_(program.add_subcommand("select", "write the vertices a handle region selects as an explicit list")),
        options_(app_) {
    options_.add("mesh", r_.mesh_path, "rest mesh the region selects from", "MESH", true);
    options_.add_list("spec", r_.spec, "one region line, e.g. fixed box 0 0 0.1 1 (see docs/handles.md)");
    options_.add("spec-file", r_.spec_file, "a handle file (regions and explicit lines) instead of SPEC", "FILE");
    options_.add("out", r_.out_path, "explicit handle file to write: lines 'index x y [z]'", "FILE");
    options_.add("report", r_.report_path, "counts as JSON", "REPORT.json");
    options_.add_flag("triangulate", r_.triangulate, "fan-split convex polygons");
  }
  const CLI::App& app() const override { return *app_; }

  int run() override {
    options_.resolve();
    if (r_.mesh_path.empty()) throw UsageError("select needs a MESH argument");
    options_.require("out");
    if (r_.spec.empty() == r_.spec_file.empty())
      throw UsageError("select needs a region SPEC (e.g. 'fixed box 0 0 1 1') or --spec-file FILE, not both");
    OutputFiles outputs;
    std::vector<std::pair<std::string, std::string>> inputs = {{r_.mesh_path, "mesh"}};
    if (!r_.spec_file.empty()) inputs.push_back({r_.spec_file, "--spec-file"});
    claim_outputs(outputs, inputs, "", "", r_.report_path);
    name_run(outputs, "select", options_);
    outputs.add_output(r_.out_path, "--out");  // a handle file: any name
    const ReadResult read = read_input_mesh(r_.mesh_path, r_.triangulate);
    validate_mesh(read.mesh, r_.mesh_path);
    Mesh mesh = read.mesh;
    if (!mesh.is_tetrahedral()) {
      try {
        mesh = to_planar(mesh);  // a planar mesh stored with z = 0 selects with 'x y' coordinates
      } catch (const MeshError&) {
      }
    }
    std::string spec_text;
    for (const std::string& word : r_.spec) spec_text += (spec_text.empty() ? "" : " ") + word;
    HandleSet handles;
    if (r_.spec_file.empty()) {
      std::istringstream in(spec_text);
      handles = parse_handles(in, "SPEC '" + spec_text + "'", mesh, mesh.dimension());
    } else {
      handles = read_handles(r_.spec_file, mesh);
    }
    outputs.write(r_.out_path, [&](std::ostream& out) {
      out << "# index x y" << (handles.positions.cols() == 3 ? " z" : "") << " (0-based), written by sqe select from "
          << one_line(r_.spec_file.empty() ? "'" + spec_text + "'" : r_.spec_file) << "\n";
      for (size_t h = 0; h < handles.vertices.size(); ++h) {
        out << handles.vertices[h];
        for (Index a = 0; a < handles.positions.cols(); ++a) out << " " << handles.positions(static_cast<Index>(h), a);
        out << "\n";
      }
    });
    if (!r_.report_path.empty()) {
      Json report;
      report["command"] = "select";
      report["mesh"] = r_.mesh_path;
      report["vertices"] = mesh.vertex_count();
      report["selected"] = handles.vertices.size();
      report["config"] = options_.config();
      write_report(outputs, r_.report_path, report);
    }
    outputs.commit();
    fmt::print("{}: {} of {} vertices selected, written to {}\n", r_.mesh_path, handles.vertices.size(),
               mesh.vertex_count(), r_.out_path);
    return 0;
  }

 private:
  CLI::App* app_;
  SelectRequest r_;
  RunOptions options_;
};

}  // namespace

std::unique_ptr<Command> add_select_command(CLI::App& program) { return std::make_unique<SelectCommand>(program); }

}  // namespace sqe::cli
