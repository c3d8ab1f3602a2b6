// `sqe render OUT.png --rest REST --handles H RESULT...`: several results of one rest mesh side
// by side, coloured by the energy density of each result (on a shared scale), flips outlined.
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "choices.h"
#include "command_run.h"
#include "render_command.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/io/file_names.h"
#include "sqe/render/gltf.h"
#include "sqe/render/render.h"

namespace sqe::cli {
namespace {

/// "AZIMUTH,ELEVATION" in degrees, two finite numbers; "auto": the principal axes, then the
/// default turn (30, 20).
std::pair<double, double> parse_view(const std::string& text) {
  if (text == "auto") return {30.0, 20.0};
  const size_t comma = text.find(',');
  try {
    if (comma != std::string::npos) {
      size_t used_a = 0, used_e = 0;
      const std::string a = text.substr(0, comma), e = text.substr(comma + 1);
      const double azimuth = std::stod(a, &used_a), elevation = std::stod(e, &used_e);
      if (used_a == a.size() && used_e == e.size() && std::isfinite(azimuth) && std::isfinite(elevation))
        return {azimuth, elevation};
    }
  } catch (const std::exception&) {
  }
  throw InvalidArgument("--view needs 'auto' or AZIMUTH,ELEVATION in degrees (two finite numbers), got '" + text + "'");
}

}  // namespace

void bind_render_options(RunOptions& o, RenderRequest& r) {
  o.add("output", r.out_path, "figure to write", "OUT.png|OUT.svg", true);
  o.add_list("results", r.result_paths, "deformed meshes of the rest mesh, one panel each");
  o.add("rest", r.rest_path, "the rest mesh (planar, or a surface: drawn shaded)", "REST_MESH");
  o.add("handles", r.handles_path, "handles file: its vertices are marked", "FILE");
  o.add("titles", r.titles, "panel titles, comma-separated (default: the file names)", "a,b,...");
  o.add("energy", r.energy,
        "colour by this per-element energy's density; planar " + per_element_energy_names(MeshKind::planar) +
            " (asap), surfaces " + per_element_energy_names(MeshKind::surface) + " (arap)",
        "NAME[:key=value,...]");
  o.add("view", r.view,
        "surfaces: the camera, 'auto' (the first result's principal axes, then turned by 30, 20 degrees) or azimuth "
        "(turn about the y axis) and elevation (tilt) in degrees",
        "auto|AZIMUTH,ELEVATION");
}

std::string render_results(const RenderRequest& r) {
  OutputFiles outputs;
  std::vector<std::pair<std::string, std::string>> inputs = {{r.rest_path, "--rest"}, {r.handles_path, "--handles"}};
  for (const auto& path : r.result_paths) inputs.emplace_back(path, "result");
  for (const auto& [path, role] : inputs) outputs.add_input(path, role);
  const bool gltf = lowercase_extension(r.out_path) == "glb";
  if (!gltf) check_image_format(r.out_path);
  if (!gltf) check_figure_size(r.out_path, static_cast<long long>(r.result_paths.size()));
  if (gltf && r.result_paths.size() != 1)
    throw InvalidArgument(r.out_path + ": a .glb holds one result, got " + std::to_string(r.result_paths.size()));
  outputs.add_output(r.out_path, "figure");
  Mesh rest = read_mesh(r.rest_path).mesh;
  validate_mesh(rest, r.rest_path);
  if (rest.is_tetrahedral()) throw MeshError(r.rest_path + ": render draws triangle meshes (planar or surfaces)");
  bool surface = false;
  try {
    rest = to_planar(rest);
  } catch (const MeshError&) {
    surface = true;
  }
  const std::pair<double, double> view = parse_view(r.view);
  std::vector<Index> handle_vertices;
  if (!r.handles_path.empty())
    handle_vertices = read_handles(r.handles_path, rest).vertices;
  std::vector<std::string> titles;
  {
    std::stringstream s(r.titles);
    std::string t;
    while (std::getline(s, t, ',')) titles.push_back(t);
  }
  const MeshKind kind = surface ? MeshKind::surface : MeshKind::planar;
  const std::string energy_text = r.energy.empty() ? default_energy(kind) : r.energy;
  const EnergyChoice choice = parse_energy_choice(energy_text);
  EnergyDescription description;
  try {
    description = find_energy(choice.name, kind);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(r.rest_path + ": " + e.what());
  }
  if (description.discretisation != Discretisation::per_element)
    throw InvalidArgument(r.rest_path + ": render colours by a per-element energy's density (" +
                          per_element_energy_names(kind) + "), not '" + choice.name + "'");
  const std::unique_ptr<Energy> energy = make_energy(description, rest, choice.given);
  const SmoothingNorm norm(rest);
  const Eigen::VectorXd area = element_measures(rest);
  std::vector<RenderPanel> panels;
  for (size_t i = 0; i < r.result_paths.size(); ++i) {
    const std::string& path = r.result_paths[i];
    Mesh result = read_mesh(path).mesh;
    if (result.vertex_count() != rest.vertex_count() || result.elements != rest.elements)
      throw InvalidArgument(path + ": not a deformation of the rest mesh (different vertices or triangles)");
    if (surface) {
      if (result.dimension() != 3) throw InvalidArgument(path + ": a deformed surface needs 3 coordinates per vertex");
    } else {
      result = to_planar(result);
    }
    RenderPanel panel;
    panel.title = i < titles.size() ? titles[i] : path;
    panel.values = evaluate_energy(*energy, norm, result.vertices, result.vertices).element_energy.cwiseQuotient(area);
    panel.flipped = surface ? surface_flipped_triangles(rest, result.vertices) : flipped_triangles(rest, result.vertices);
    panel.handles = handle_vertices;
    panel.mesh = std::move(result);
    panels.push_back(std::move(panel));
  }
  RenderOptions options;
  options.colorbar_label = choice.name + " density";
  options.azimuth_degrees = view.first;
  options.elevation_degrees = view.second;
  options.principal_axes = r.view == "auto";
  if (gltf) {
    write_gltf(outputs, r.out_path, panels.front().mesh, panels.front().values, panels.front().flipped);
  } else {
    render_panels(outputs, r.out_path, panels, options);
  }
  outputs.commit();
  return fmt::format("wrote {} ({} panels)", r.out_path, panels.size());
}

namespace {

void render_figure(RenderRequest& r, RunOptions& o) {
  if (r.out_path.empty() || r.result_paths.empty()) throw UsageError("render needs OUT.png and at least one RESULT mesh");
  o.require("rest");
  fmt::print("{}\n", render_results(r));
}

}  // namespace

std::unique_ptr<Command> add_render_command(CLI::App& program) { return declared_command(program, bind_render_options, render_figure); }

}  // namespace sqe::cli
