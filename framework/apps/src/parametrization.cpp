#include "sqe/apps/parametrization.h"

#include "sqe/apps/problems.h"
#include "sqe/apps/slim_parametrization.h"

#include <Eigen/SVD>
#include <chrono>
#include <limits>
#include <set>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sqe/backends.h"
#include "sqe/energies/gradient_field.h"
#include "sqe/energies/arap_parametrization.h"
#include "sqe/energies/lscm.h"
#include "sqe/energies/rotation_fit.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energies/surface_geometry.h"
#include "sqe/errors.h"
#include "sqe/topology.h"

namespace sqe {

namespace {

/// check_disk_topology with the boundary loops and the interior edge count already known.
void check_disk_topology(const Mesh& surface, const std::vector<std::vector<Index>>& loops, Index interior_edges,
                         const std::string& source) {
  auto fail = [&](const std::string& what) {
    throw MeshError(located(source, what + "; parametrisation needs a topological disk (one boundary loop, genus 0)"));
  };
  const Components components = connected_components(surface);
  Index edges = interior_edges;
  for (const auto& l : loops) edges += static_cast<Index>(l.size());
  const long euler = static_cast<long>(surface.vertex_count()) - edges + surface.element_count();
  if (components.count > 1) fail("the mesh has " + std::to_string(components.count) + " connected components");
  if (loops.empty()) {
    std::ostringstream s;
    s << "the mesh is closed (no boundary), genus " << (2 - euler) / 2 << "; cut it open first";
    fail(s.str());
  }
  const long genus = (2 - euler - static_cast<long>(loops.size())) / 2;
  if (loops.size() > 1)
    fail("the mesh has " + std::to_string(loops.size()) + " boundary loops (genus " + std::to_string(genus) + ")");
  if (genus > 0) fail("the mesh is a disk with " + std::to_string(genus) + " handles (genus " + std::to_string(genus) + ")");
}

/// default_pins with the boundary loops already known.
HandleSet default_pins(const Mesh& surface, const std::vector<std::vector<Index>>& loops) {
  if (loops.empty()) throw MeshError("default pins need a boundary");
  std::vector<Index> boundary;
  for (const auto& l : loops) boundary.insert(boundary.end(), l.begin(), l.end());
  auto farthest = [&](Index from) {
    Index best = from;
    double d = -1;
    for (Index v : boundary) {
      const double dv = (surface.vertices.row(v) - surface.vertices.row(from)).norm();
      if (dv > d) {
        d = dv;
        best = v;
      }
    }
    return best;
  };
  const Index a = farthest(boundary.front());
  const Index b = farthest(a);
  HandleSet pins;
  pins.vertices = {a, b};
  pins.positions.resize(2, 2);
  pins.positions << 0.0, 0.0, (surface.vertices.row(a) - surface.vertices.row(b)).norm(), 0.0;
  return pins;
}

}  // namespace

void check_disk_topology(const Mesh& surface, const std::string& source) {
  check_disk_topology(surface, interior_facets(surface), source);
}

void check_disk_topology(const Mesh& surface, const InteriorFacets& facets, const std::string& source) {
  check_disk_topology(surface, boundary_loops(surface, facets), facets.count(), source);
}

HandleSet default_pins(const Mesh& surface) { return default_pins(surface, boundary_loops(surface)); }

UvDistortion uv_distortion(const Mesh& surface, const Eigen::MatrixXd& uv) {
  UvDistortion d;
  const Index T = surface.element_count();
  Eigen::VectorXd conformal(T), area(T), isometric(T);
  const double inf = std::numeric_limits<double>::infinity();
  tbb::parallel_for(tbb::blocked_range<Index>(0, T, 4096), [&](const tbb::blocked_range<Index>& range) {
    for (Index t = range.begin(); t != range.end(); ++t) {
      const Eigen::Vector2d s = singular_values(uv_deformation_gradient(surface, t, uv));
      conformal(t) = s(1) > 0 ? s(0) / s(1) : inf;
      area(t) = s(0) * s(1);
      isometric(t) = s(1) > 0 ? std::max(s(0), 1.0 / s(1)) : inf;
    }
  });
  const Eigen::VectorXd weights = element_measures(surface);
  d.conformal = summarize(conformal, weights);
  d.area = summarize(area, weights);
  d.isometric = summarize(isometric, weights);
  d.conformal_per_element = conformal;
  return d;
}

std::vector<Index> uv_flipped_triangles(const Mesh& surface, const Eigen::MatrixXd& uv) {
  std::vector<Index> flipped;
  for (Index t = 0; t < surface.element_count(); ++t)
    if (signed_area(uv.row(surface.elements(t, 0)), uv.row(surface.elements(t, 1)), uv.row(surface.elements(t, 2))) <= 0.0)
      flipped.push_back(t);
  return flipped;
}

Eigen::MatrixXd harmonic_disk_map(const Mesh& surface, const SmoothingNorm& norm, const SolverOptions& solver) {
  if (boundary_loops(surface).size() != 1) throw MeshError("a harmonic disk map needs exactly one boundary loop");
  // Boundary on a circle by arc length, radius giving the circle the surface's area.
  const HandleSet boundary = boundary_on_circle(surface);
  // Interior: minimise the Dirichlet energy ||G U||^2 (zero target gradients).
  const PoissonEnergy dirichlet(surface, Eigen::MatrixXd::Zero(3 * surface.element_count(), 2));
  const EnergyMinimizer minimizer(dirichlet, norm, {boundary.vertices, {}, {}}, solver);
  if (!minimizer.factorization_status().success) throw SolverError("harmonic start: " + minimizer.factorization_status().message);
  const MinimizerResult r = minimizer.solve(boundary.positions);
  if (!r.status.success) throw SolverError("harmonic start: " + r.status.message);
  return r.positions;
}

namespace {

/// Throws MeshError unless `surface` is a disk (its boundary loops from the norm's interior
/// edges: one sort of all half-edges for the loops, the check and the default pins), and returns
/// the user's pins (one (u, v) each, else InvalidArgument) or the default pair.
HandleSet disk_pins(const Mesh& surface, const SmoothingNorm& norm, const HandleSet* user_pins) {
  const std::vector<std::vector<Index>> loops = boundary_loops(surface, norm.facets());
  check_disk_topology(surface, loops, norm.facets().count(), "");
  HandleSet pins = user_pins ? *user_pins : default_pins(surface, loops);
  if (pins.positions.cols() != 2 || pins.positions.rows() != static_cast<Index>(pins.vertices.size()))
    throw InvalidArgument("pins need one (u, v) per vertex");
  return pins;
}

/// LSCM or ARAP parametrisation as an energy description of surfaces (not registered: the
/// registry's surface energies deform; these map to the plane).
EnergyDescription parametrization_description(const Mesh& surface, const ParametrizeOptions& options) {
  if (surface.simplex_size() != 3 || surface.dimension() != 3)
    throw MeshError("parametrisation needs a triangle mesh with 3 coordinates per vertex");
  if (options.method == ParametrizeMethod::slim)
    throw InvalidArgument("slim is not a problem of W_n's form: parametrize runs it");
  EnergyDescription d;
  d.mesh_kind = MeshKind::surface;
  if (options.method == ParametrizeMethod::lscm) {
    d.name = "lscm";
    d.solve = EnergySolve::linear;
    d.make = [](const Mesh& mesh, const EnergyParameters&) { return std::make_unique<LscmEnergy>(mesh); };
  } else {
    d.name = "arap";
    d.solve = EnergySolve::local_global;
    d.make = [](const Mesh& mesh, const EnergyParameters&) { return std::make_unique<ArapParametrizationEnergy>(mesh); };
  }
  return d;
}


}  // namespace

ParametrizationProblem::ParametrizationProblem(const Mesh& surface, const HandleSet* user_pins,
                                               const ParametrizeOptions& options)
    : Problem(surface, parametrization_description(surface, options), HandleSet{}, HandleSet{},
              deformation_problem_options({}, options.norm, options.solver, options.iteration)),
      parametrize_(options),
      user_pins_(user_pins != nullptr) {
  build_norm();
  pins_ = disk_pins(mesh_, static_cast<const SmoothingNorm&>(norm()), user_pins);
  hard_ = pins_;
  if (iterates()) {
    arap_start_ = solve_start();
    // ARAP fixes the scale itself: with the default pins only the first is kept, where the start
    // puts it (a second pin at the 3D distance would force the chord length of the surface onto
    // the map). User pins are kept as given.
    if (!user_pins_) {
      hard_.vertices.resize(1);
      hard_.positions = arap_start_->positions.row(hard_.vertices[0]);
    }
  } else {
    check_targets_distinct(pins_, energy_->constrained_vertices_needed(), "pins", "lscm");
  }
  build_minimizer();
}

ParametrizationProblem::~ParametrizationProblem() = default;

ParametrizationProblem::Start ParametrizationProblem::solve_start() {
  Start start;
  const SmoothingNorm& smoothing = static_cast<const SmoothingNorm&>(norm());
  if (parametrize_.init == ParametrizeStart::harmonic) {
    start.positions = harmonic_disk_map(mesh_, smoothing, options_.solver);
    add_counts(1, 1);  // its own minimizer: one analysis, one factorisation
    return start;
  }
  const LscmEnergy lscm(mesh_);
  check_targets_distinct(pins_, lscm.constrained_vertices_needed(), "pins", "lscm");
  std::unique_ptr<EnergyMinimizer> conformal;
  count(nullptr, [&]() -> const EnergyMinimizer& {
    conformal = std::make_unique<EnergyMinimizer>(lscm, smoothing, VertexConstraints::of(pins_), options_.solver);
    return *conformal;
  });
  if (!conformal->factorization_status().success) throw SolverError("lscm: " + conformal->factorization_status().message);
  const MinimizerResult r = conformal->solve(pins_.positions);
  if (!r.status.success) throw SolverError("lscm: " + r.status.message);
  start.cost.times += conformal->setup_times();
  start.cost.times += r.times;
  record_solver(start.cost, *conformal);
  start.positions = r.positions;
  return start;
}

void ParametrizationProblem::changed(Change change) {
  if (change == Change::norm) arap_start_.reset();  // the start of another norm is solved again
}

Eigen::MatrixXd ParametrizationProblem::default_start(SolveSummary& out, const ProgressCallback& progress) {
  if (!begin_stage(progress, "arap start (" + to_string(parametrize_.init) + ")", 0)) return {};
  if (!arap_start_) arap_start_ = solve_start();
  out.times += arap_start_->cost.times;
  arap_start_->cost = SolveSummary{};  // its cost counts once
  return arap_start_->positions;
}

ParametrizeResult ParametrizationProblem::solve(const ProgressCallback& progress) {
  ParametrizeResult out;
  static_cast<SolveSummary&>(out) = solve_summary(progress);
  out.pins = hard_;
  if (out.result.positions.size() == 0) return out;  // stopped before a result
  out.uv = out.result.positions;
  out.flipped = uv_flipped_triangles(mesh_, out.uv);
  out.distortion = uv_distortion(mesh_, out.uv);
  return out;
}

ParametrizeResult parametrize(const Mesh& surface, const HandleSet* user_pins, const ParametrizeOptions& options) {
  if (options.method != ParametrizeMethod::slim) return ParametrizationProblem(surface, user_pins, options).solve();
  if (surface.simplex_size() != 3 || surface.dimension() != 3)
    throw MeshError("parametrisation needs a triangle mesh with 3 coordinates per vertex");
  const SmoothingNorm norm(surface, options.norm);
  ParametrizeResult out;
  out.pins = disk_pins(surface, norm, user_pins);
  // E_SD fixes scale and rotation itself: one pinned vertex (the first default pin, where the
  // Tutte map puts it) removes the translations. A user pin moves the start onto it (E_SD is
  // translation invariant); more pins cannot be met by a flip-free start in general.
  if (user_pins && out.pins.vertices.size() != 1)
    throw InvalidArgument("slim takes at most one pin (it fixes the translation; the energy fixes scale and rotation), got " +
                          std::to_string(out.pins.vertices.size()));
  auto clock = std::chrono::steady_clock::now();
  Eigen::MatrixXd start = tutte_disk_map(surface, options.tutte, options.solver);
  const Index pin = out.pins.vertices[0];
  if (pin < 0 || pin >= surface.vertex_count())
    throw InvalidArgument("slim: pin vertex " + std::to_string(pin) + " is out of range [0, " +
                          std::to_string(surface.vertex_count()) + ")");
  if (user_pins) start.rowwise() += out.pins.positions.row(0) - start.row(pin);
  const double tutte_seconds = seconds_since(clock);
  SlimResult slim = minimize_slim(surface, start, pin, norm, options.solver, options.iteration);
  slim.times.factorization += tutte_seconds;  // the Tutte solve: its assembly and factorisation
  out.stop_reason = slim.stop_reason;
  static_cast<SolveSummary&>(out) = std::move(slim);
  out.pins.vertices.resize(1);
  out.pins.positions = out.result.positions.row(pin);
  out.uv = out.result.positions;
  out.flipped = uv_flipped_triangles(surface, out.uv);
  out.distortion = uv_distortion(surface, out.uv);
  return out;
}

}  // namespace sqe
