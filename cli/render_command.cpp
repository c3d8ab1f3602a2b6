// `sqe render OUT.png --rest REST --handles H RESULT...`: several results of one rest mesh side
// by side, coloured by the energy density of each result (on a shared scale), flips outlined.
#include <iostream>
#include <sstream>

#include "arguments.h"
#include "commands.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/render/render.h"

namespace sqe::cli {

int render_command(const std::vector<std::string>& args) {
  const Arguments a(args, {"rest", "handles", "titles", "energy"}, {});
  if (a.positionals().size() < 2) throw UsageError("render needs OUT.png and at least one RESULT mesh");
  const std::string out = a.positionals()[0];
  const Mesh rest = to_planar(read_mesh(a.required("rest")).mesh);
  validate_mesh(rest, a.required("rest"));
  std::vector<Index> handle_vertices;
  if (a.has("handles")) handle_vertices = read_handles(a.get("handles"), rest.vertex_count(), 2).vertices;
  std::vector<std::string> titles;
  {
    std::stringstream s(a.get("titles"));
    std::string t;
    while (std::getline(s, t, ',')) titles.push_back(t);
  }
  const std::string energy_name = a.get("energy", "asap");
  std::unique_ptr<Energy> energy;
  if (energy_name == "asap") energy = std::make_unique<AsapEnergy>(rest);
  else if (energy_name == "larap") energy = std::make_unique<LarapEnergy>(rest);
  else if (energy_name == "arap") energy = std::make_unique<PlanarArapEnergy>(rest);
  else throw InvalidArgument("render colours by asap, larap or arap energy density, not '" + energy_name + "'");
  const SmoothingNorm norm(rest);
  const Eigen::VectorXd area = element_measures(rest);
  std::vector<RenderPanel> panels;
  for (size_t i = 1; i < a.positionals().size(); ++i) {
    const std::string path = a.positionals()[i];
    Mesh result = read_mesh(path).mesh;
    if (result.vertex_count() != rest.vertex_count() || result.elements != rest.elements)
      throw InvalidArgument(path + ": not a deformation of the rest mesh (different vertices or triangles)");
    result = to_planar(result);
    RenderPanel panel;
    panel.title = i - 1 < titles.size() ? titles[i - 1] : path;
    panel.values = evaluate_energy(*energy, norm, result.vertices, result.vertices).element_energy.cwiseQuotient(area);
    panel.flipped = flipped_triangles(rest, result.vertices);
    panel.handles = handle_vertices;
    panel.mesh = std::move(result);
    panels.push_back(std::move(panel));
  }
  RenderOptions options;
  options.colorbar_label = energy_name + " density";
  render_panels(out, panels, options);
  std::cout << "wrote " << out << " (" << panels.size() << " panels)\n";
  return 0;
}

}  // namespace sqe::cli
