// `sqe render OUT.png --rest REST --handles H RESULT...`: several results of one rest mesh side
// by side, coloured by the energy density of each result (on a shared scale), flips outlined.
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "choices.h"
#include "command_run.h"
#include "render_command.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/volume_metrics.h"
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

constexpr const char* kFields = "energy|isometric|conformal|NAME";

/// The per-element field `name` of `result` against `rest` (any kind): the distortions of the
/// deformation gradients as deform and flow write them.   -> |T|
/// The per-element field `name` the reader found in the file, or null.
const ElementField* stored_field(const ReadResult& read, const std::string& name) {
  for (const ElementField& f : read.element_fields)
    if (f.name == name) return &f;
  return nullptr;
}

/// The names of the file's per-element fields, for a message ("none" without).
std::string field_names(const ReadResult& read) {
  std::string names;
  for (const ElementField& f : read.element_fields) names += (names.empty() ? "" : ", ") + f.name;
  return names.empty() ? "none" : names;
}

Eigen::VectorXd distortion_field(const std::string& name, const Mesh& rest, const Mesh& result, bool surface) {
  if (rest.is_tetrahedral()) {
    const VolumeQuality q = volume_quality(rest, result.vertices);
    return name == "isometric" ? q.isometric_per_element : q.conformal_per_element;
  }
  const PlanarDistortion d = surface ? surface_distortion(rest, result.vertices) : planar_distortion(rest, result.vertices);
  return name == "isometric" ? d.isometric_per_element : d.conformal_per_element;
}

}  // namespace

void bind_render_options(RunOptions& o, RenderRequest& r) {
  o.add("output", r.out_path, "figure to write", "OUT.png|OUT.svg", true);
  o.add_list("results", r.result_paths, "deformed meshes of the rest mesh, one panel each");
  o.add("rest", r.rest_path, "the rest mesh (planar, a surface, or tets: their boundary; surfaces and tets drawn shaded)",
        "REST_MESH");
  o.add("handles", r.handles_path, "handles file: its vertices are marked", "FILE");
  o.add("titles", r.titles, "panel titles, comma-separated (default: the file names)", "a,b,...");
  o.add("energy", r.energy,
        "--field energy: colour by this per-element energy's density; planar " + per_element_energy_names(MeshKind::planar) +
            " (asap), surfaces " + per_element_energy_names(MeshKind::surface) + " (arap), tets " +
            per_element_energy_names(MeshKind::tet) + " (arap)",
        "NAME[:key=value,...]");
  o.add("field", r.field,
        "colour by: a per-element field of that name stored in each result file (.vtk, .vtu), else energy "
        "(--energy's density), isometric (max(sigma1, 1/sigma_min)) or conformal (sigma_max/sigma_min) distortion "
        "of each element, computed",
        kFields);
  bind_figure_options(o, r.figure, "");
}

std::string render_results(const RenderRequest& r) {
  OutputFiles outputs;
  std::vector<std::pair<std::string, std::string>> inputs = {{r.rest_path, "--rest"}, {r.handles_path, "--handles"}};
  for (const auto& path : r.result_paths) inputs.emplace_back(path, "result");
  for (const auto& [path, role] : inputs) outputs.add_input(path, role);
  const bool gltf = lowercase_extension(r.out_path) == "glb";
  if (!gltf) check_image_format(r.out_path);
  if (!gltf) check_figure_size(r.out_path, static_cast<long long>(r.result_paths.size()), render_options(r.figure));
  if (gltf && r.result_paths.size() != 1)
    throw InvalidArgument(r.out_path + ": a .glb holds one result, got " + std::to_string(r.result_paths.size()));
  outputs.add_output(r.out_path, "figure");
  Mesh rest = read_mesh(r.rest_path).mesh;
  validate_mesh(rest, r.rest_path);
  const bool computed = r.field == "energy" || r.field == "isometric" || r.field == "conformal";
  if (r.field.empty()) throw InvalidArgument("--field needs a name (" + std::string(kFields) + ")");
  if (r.field != "energy" && !r.energy.empty())
    throw InvalidArgument("--energy does not apply to --field " + r.field + " (it names the energy of --field energy)");
  const bool tets = rest.is_tetrahedral();
  rest = planar_if_flat(std::move(rest));
  const bool surface = !rest.is_planar();
  if (surface && r.figure.rest_outline)
    throw InvalidArgument("--rest-outline is for planar meshes: " + r.rest_path + " is " + (tets ? "tetrahedral" : "a surface"));
  RenderOptions options = render_options(r.figure);
  std::vector<Index> handle_vertices;
  if (!r.handles_path.empty())
    handle_vertices = read_handles(r.handles_path, rest).vertices;
  std::vector<std::string> titles;
  {
    std::stringstream s(r.titles);
    std::string t;
    while (std::getline(s, t, ',')) titles.push_back(t);
  }
  const MeshKind kind = tets ? MeshKind::tet : surface ? MeshKind::surface : MeshKind::planar;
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
  bool from_file = false;  // the field is read from the result files, not computed
  for (size_t i = 0; i < r.result_paths.size(); ++i) {
    const std::string& path = r.result_paths[i];
    ReadResult read = read_mesh(path);
    Mesh result = std::move(read.mesh);
    if (result.vertex_count() != rest.vertex_count() || result.elements != rest.elements)
      throw InvalidArgument(path + ": not a deformation of the rest mesh (different vertices or triangles)");
    if (surface) {
      if (result.dimension() != 3) throw InvalidArgument(path + ": a deformed " + (tets ? "tet mesh" : "surface") +
                                                         " needs 3 coordinates per vertex");
    } else {
      result = to_planar(result);
    }
    const ElementField* stored = stored_field(read, r.field);
    if (!stored && !computed)
      throw InvalidArgument(path + ": has no per-element field '" + r.field + "' (its fields: " + field_names(read) +
                            "; computed: energy, isometric, conformal)");
    if (stored && stored->values.size() != result.element_count())
      throw InvalidArgument(path + ": field '" + r.field + "' has " + std::to_string(stored->values.size()) +
                            " values for " + std::to_string(result.element_count()) + " elements");
    if (i == 0) from_file = stored != nullptr;
    else if (from_file != (stored != nullptr))
      throw InvalidArgument(path + ": --field " + r.field + " is stored in some results and computed for others: one scale needs one kind");
    const Eigen::VectorXd values =
        stored                ? stored->values
        : r.field == "energy" ? Eigen::VectorXd(evaluate_energy(*energy, norm, result.vertices, result.vertices)
                                                    .element_energy.cwiseQuotient(area))
                              : distortion_field(r.field, rest, result, surface);
    const std::vector<Index> flipped = tets      ? volume_quality(rest, result.vertices).inverted
                                       : surface ? surface_flipped_triangles(rest, result.vertices)
                                                 : flipped_triangles(rest, result.vertices);
    // Tets: the boundary surface, each face taking its tet's value (element_panel).
    RenderPanel panel = element_panel(i < titles.size() ? titles[i] : path, result, values, flipped, handle_vertices);
    if (r.figure.rest_outline) panel.rest_outline = rest.vertices;
    panels.push_back(std::move(panel));
  }
  options.colorbar_label = from_file ? r.field : r.field == "energy" ? choice.name + " density" : r.field + " distortion";
  if (!from_file && r.field != "energy") options.low = 1.0;  // a rigid motion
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
