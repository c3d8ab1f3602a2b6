// `sqe check MESH`: read and validate a mesh, print what it is: sizes, components, boundary
// loops, genus, element quality, and whether it looks like a triangle soup (nothing shared: weld
// first), its bounding box and scale (for writing region handles). Tet meshes with slivers are
// refused unless --allow-slivers (mesh_quality_options.h: the rule deform applies too), and a tet
// file whose own triangles are not its tets' boundary is told so, with the counts.
#include <algorithm>
#include <array>
#include <map>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "command_run.h"
#include "mesh_quality_options.h"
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

/// How a tet file's own triangles (ReadResult::file_triangles) compare with the boundary of its
/// tets, as unordered vertex triples.
struct FileTriangleAgreement {
  Index file_triangles = 0;
  Index on_boundary = 0;         // file triangles that are boundary faces
  Index boundary_not_in_file = 0;  // boundary faces the file does not list
  /// Every file triangle is a boundary face (a file may list only part of its boundary, e.g.
  /// Gmsh's physical surfaces); triangles inside or outside the tets are what it is told.
  bool agrees() const { return on_boundary == file_triangles; }
};

using Triple = std::array<Index, 3>;

Triple sorted_triple(Index a, Index b, Index c) {
  Triple t{a, b, c};
  std::sort(t.begin(), t.end());
  return t;
}

FileTriangleAgreement compare_file_triangles(const BoundarySurface& boundary,
                                             const Eigen::Matrix<Index, Eigen::Dynamic, 3, Eigen::RowMajor>& file) {
  std::set<Triple> faces;  // in the tet mesh's vertex numbers
  const Mesh& s = boundary.surface;
  for (Index f = 0; f < s.element_count(); ++f)
    faces.insert(sorted_triple(boundary.vertex(s.elements(f, 0)), boundary.vertex(s.elements(f, 1)),
                               boundary.vertex(s.elements(f, 2))));
  FileTriangleAgreement a;
  a.file_triangles = static_cast<Index>(file.rows());
  std::set<Triple> matched;
  for (Index f = 0; f < file.rows(); ++f) {
    const Triple t = sorted_triple(file(f, 0), file(f, 1), file(f, 2));
    if (faces.count(t)) {
      ++a.on_boundary;
      matched.insert(t);
    }
  }
  a.boundary_not_in_file = static_cast<Index>(faces.size() - matched.size());
  return a;
}

Json point_json(const Eigen::VectorXd& p) {
  Json a = Json::array();
  for (Index i = 0; i < p.size(); ++i) a.push_back(p(i));
  return a;
}

std::string point_text(const Eigen::VectorXd& p) {
  std::string text;
  for (Index i = 0; i < p.size(); ++i) text += fmt::format("{}{:g}", i ? " " : "", p(i));
  return text;
}

struct CheckRequest {
  std::string mesh_path, report_path;
  bool triangulate = false, allow_unreferenced = false;
  MeshQualityChoice quality;
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "check";
  static constexpr const char* summary = "read and validate a mesh; print its topology";
};

void bind_check_options(RunOptions& o, CheckRequest& r) {
  o.add("mesh", r.mesh_path, "mesh to check", "MESH", true);
  o.add_report(r.report_path, "the same as JSON");
  o.add_flag("triangulate", r.triangulate, "fan-split convex polygons");
  o.add_flag("allow-unreferenced", r.allow_unreferenced, "accept vertices no element uses");
  bind_mesh_quality_options(o, r.quality);
}

void check_mesh(CheckRequest& r, RunOptions& o) {
  if (r.mesh_path.empty()) throw UsageError("check needs exactly one MESH argument");
  const std::string& path = r.mesh_path;
  CommandRun run("check", o);
  run.claim({{path, "mesh"}}, "", "", r.report_path);
  run.name();
  ValidationOptions validation = validation_options(r.quality);
  validation.allow_unreferenced_vertices = r.allow_unreferenced;
  // Inverted and zero-volume tets are refused by the validation, always.
  const ReadResult read = run.read(path, r.triangulate, validation);
  const Mesh& mesh = read.mesh;
  const bool tets = mesh.is_tetrahedral();
  // Near-degenerate elements are validate_mesh's (--min-quality); slivers are a tet matter.
  const QualitySummary quality = sliver_rule(mesh, path, r.quality);
  const Index components = element_components(mesh);
  const Index interior = interior_facets(mesh).count();
  // Triangles: the surface itself. Tets: its boundary surface (closed: no loops).
  const BoundarySurface boundary = tets ? boundary_surface(mesh) : BoundarySurface{};
  const Mesh surface = tets ? boundary.surface : mesh;
  const FileTriangleAgreement file_triangles =
      tets ? compare_file_triangles(boundary, read.file_triangles) : FileTriangleAgreement{};
  const Eigen::VectorXd low = mesh.vertices.colwise().minCoeff().transpose();
  const Eigen::VectorXd high = mesh.vertices.colwise().maxCoeff().transpose();
  const double diagonal = bounding_box_diagonal(mesh.vertices), edge = mean_edge_length(mesh);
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
  report["bounding_box"] = {{"min", point_json(low)}, {"max", point_json(high)}, {"diagonal", diagonal}};
  report["mean_edge_length"] = edge;
  if (tets && file_triangles.file_triangles > 0)
    report["file_triangles"] = {{"count", file_triangles.file_triangles},
                                {"on_boundary", file_triangles.on_boundary},
                                {"boundary_faces_not_in_file", file_triangles.boundary_not_in_file},
                                {"agrees", file_triangles.agrees()}};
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
  fmt::print("{}: bounding box ({}) to ({}), diagonal {:g}, mean edge length {:g}\n", path, point_text(low),
             point_text(high), diagonal, edge);
  if (!file_triangles.agrees())
    spdlog::warn("{}: the file's {} triangles are not the boundary of its tetrahedra: {} of them are boundary faces, "
                 "{} of the {} boundary faces are not among them (tets filling the convex hull of a surface, or "
                 "interface triangles?)",
                 path, file_triangles.file_triangles, file_triangles.on_boundary, file_triangles.boundary_not_in_file,
                 surface.element_count());
}

}  // namespace

std::unique_ptr<Command> add_check_command(CLI::App& program) { return declared_command(program, bind_check_options, check_mesh); }

}  // namespace sqe::cli
