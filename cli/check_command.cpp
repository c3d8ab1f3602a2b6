// `sqe check MESH`: read and validate a mesh, print what it is: sizes, components, boundary
// loops, genus, element quality, and whether it looks like a triangle soup (nothing shared: weld
// first). Tet meshes with slivers (quality below kSliverQuality) are refused unless --allow-slivers.
#include <algorithm>
#include <map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "command_run.h"
#include "sqe/boundary_surface.h"
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/topology.h"

namespace sqe::cli {
namespace {

/// Components with at least one element (an unreferenced vertex is a component of its own in
/// connected_components, but no part of the surface).
Index element_components(const Mesh& mesh) {
  const Components c = connected_components(mesh);
  std::vector<bool> used(static_cast<size_t>(c.count), false);
  for (Index t = 0; t < c.element_component.size(); ++t) used[static_cast<size_t>(c.element_component(t))] = true;
  return static_cast<Index>(std::count(used.begin(), used.end(), true));
}

/// Euler characteristic V - E + F of a triangle mesh, counting referenced vertices only.
Index euler_characteristic(const Mesh& triangles) {
  std::vector<bool> referenced(static_cast<size_t>(triangles.vertex_count()), false);
  std::map<std::pair<Index, Index>, int> edges;
  for (Index t = 0; t < triangles.element_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Index a = triangles.elements(t, k), b = triangles.elements(t, (k + 1) % 3);
      referenced[static_cast<size_t>(a)] = true;
      edges[{std::min(a, b), std::max(a, b)}] = 1;
    }
  const auto vertices = static_cast<Index>(std::count(referenced.begin(), referenced.end(), true));
  return vertices - static_cast<Index>(edges.size()) + triangles.element_count();
}

struct CheckRequest {
  std::string mesh_path, report_path;
  bool triangulate = false, allow_unreferenced = false, allow_slivers = false;
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "check";
  static constexpr const char* summary = "read and validate a mesh; print its topology";
};

void bind_check_options(RunOptions& o, CheckRequest& r) {
  o.add("mesh", r.mesh_path, "mesh to check", "MESH", true);
  o.add_report(r.report_path, "the same as JSON");
  o.add_flag("triangulate", r.triangulate, "fan-split convex polygons");
  o.add_flag("allow-unreferenced", r.allow_unreferenced, "accept vertices no element uses");
  o.add_flag("allow-slivers", r.allow_slivers,
             fmt::format("accept tetrahedra of quality below {:g} (slivers; reported all the same)", kSliverQuality));
}

void check_mesh(CheckRequest& r, RunOptions& o) {
  if (r.mesh_path.empty()) throw UsageError("check needs exactly one MESH argument");
  const std::string& path = r.mesh_path;
  CommandRun run("check", o);
  run.claim({{path, "mesh"}}, "", "", r.report_path);
  run.name();
  ValidationOptions validation;
  validation.allow_unreferenced_vertices = r.allow_unreferenced;
  // Inverted and zero-volume tets are refused by the validation, always.
  const Mesh mesh = run.read_mesh(path, r.triangulate, validation);
  const bool tets = mesh.is_tetrahedral();
  // Near-degenerate triangles are validate_mesh's (minimum_quality); slivers are a tet matter.
  const QualitySummary quality = summarize_quality(mesh, tets ? kSliverQuality : 0.0);
  if (!quality.below.empty() && !r.allow_slivers)
    throw MeshError(path + ": " + quality.describe_below() + "; --allow-slivers accepts them");
  const Index components = element_components(mesh);
  const Index interior = interior_facets(mesh).count();
  // Triangles: the surface itself. Tets: its boundary surface (closed: no loops).
  const Mesh surface = tets ? boundary_surface(mesh).surface : mesh;
  const Index surface_components = tets ? element_components(surface) : components;
  const Index loops = static_cast<Index>(boundary_loops(surface).size());
  // Sum over components of the genus g_c = (2 - chi_c - b_c) / 2.
  const Index genus = (2 * surface_components - euler_characteristic(surface) - loops) / 2;
  const bool soup = interior == 0 && components > 1;
  const Index coincident = coincident_vertex_count(mesh);

  Json report;
  report["command"] = "check";
  report["mesh"] = path;
  report["vertices"] = mesh.vertex_count();
  report["elements"] = mesh.element_count();
  report["element_type"] = tets ? "tetrahedra" : "triangles";
  report["components"] = components;
  report[tets ? "interior_faces" : "interior_edges"] = interior;
  if (tets) report["boundary_faces"] = surface.element_count();
  report["boundary_loops"] = loops;
  report["genus"] = genus;
  report["quality_measure"] = tets ? "volume-length ratio 6 sqrt(2) V / l_rms^3" : "4 sqrt(3) A / sum of squared edges";
  report["minimum_quality"] = quality.minimum;
  report["mean_quality"] = quality.mean;
  report["worst_element"] = quality.worst;
  if (tets) {
    report["sliver_quality"] = kSliverQuality;
    report["slivers"] = quality.below.size();
    report["sliver_elements"] = quality.below;
  }
  report["soup"] = soup;
  report["coincident_vertices"] = coincident;
  report["config"] = run.config();
  run.commit(r.report_path, report);

  std::string line = fmt::format("{}: {} vertices, {} {}, {} component(s)", path, mesh.vertex_count(),
                                 mesh.element_count(), tets ? "tetrahedra" : "triangles", components);
  if (tets) line += fmt::format(", boundary surface of {} triangles", surface.element_count());
  line += fmt::format(", {} boundary loop(s), genus {}, {} {}, quality min {:g} mean {:g}", loops, genus, interior,
                      tets ? "interior faces" : "interior edges", quality.minimum, quality.mean);
  if (tets) line += fmt::format(", {} sliver(s)", quality.below.size());
  if (soup)
    line += fmt::format(": a soup ({} elements share no {}); weld duplicate vertices", mesh.element_count(),
                        tets ? "face" : "edge");
  else if (coincident > 0)
    line += fmt::format(": {} vertices share their position with another (an unwelded seam: the pieces deform "
                        "apart); weld duplicate vertices", coincident);
  else
    line += ": ok";
  fmt::print("{}\n", line);
  if (!quality.below.empty()) spdlog::warn("{}: {} (accepted: --allow-slivers)", path, quality.describe_below());
}

}  // namespace

std::unique_ptr<Command> add_check_command(CLI::App& program) { return declared_command(program, bind_check_options, check_mesh); }

}  // namespace sqe::cli
