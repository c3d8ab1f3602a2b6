// The coupled local step (docs/local-global.md): a sweep minimises J(u, c) = ||E u - c||^2_{W_n}
// over each element's target with its neighbours' held, so the local/global iteration descends
// in J at any beta; at beta 0 it is the paper's local step bit for bit.
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <memory>
#include <set>

#include "sqe/coupled_local_step.h"
#include "sqe/energies/arap_parametrization.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energies/spokes_rims_arap.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energies/volume_arap.h"
#include "sqe/errors.h"
#include "sqe/local_global.h"
#include "sqe/mesh_generators.h"
#include "sqe/parallelism.h"
#include "sqe/smoothed_normal_matrix.h"
#include "sqe/sparse_products.h"
#include "test_support.h"

namespace sqe {
namespace {

/// An energy with its mesh, handles (hard vertices and their targets) and a start.
struct Scene {
  std::string name;
  std::shared_ptr<const Energy> energy;
  std::vector<Index> handles;
  Eigen::MatrixXd targets;  // |handles| x d
  Eigen::MatrixXd start;    // |V| x d
};

/// The vertices of `mesh` whose coordinate `axis` is below `low` or above `high`.
std::vector<Index> vertices_where(const Mesh& mesh, int axis, const std::function<bool(double)>& keep) {
  std::vector<Index> out;
  for (Index v = 0; v < mesh.vertex_count(); ++v)
    if (keep(mesh.vertices(v, axis))) out.push_back(v);
  return out;
}

/// Handles at both ends along x: the low end held, the high end moved by `motion`; the start is
/// the rest pose with the handles at their targets.
Scene with_end_handles(std::string name, std::shared_ptr<const Energy> energy, double low, double high,
                       const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& motion) {
  Scene s;
  s.name = std::move(name);
  const Mesh& mesh = energy->mesh();
  s.energy = std::move(energy);
  s.handles = vertices_where(mesh, 0, [&](double x) { return x <= low || x >= high; });
  s.start = mesh.vertices.leftCols(s.energy->coordinates());
  s.targets.resize(static_cast<Index>(s.handles.size()), s.start.cols());
  for (size_t h = 0; h < s.handles.size(); ++h) {
    const Eigen::VectorXd p = s.start.row(s.handles[h]).transpose();
    s.targets.row(static_cast<Index>(h)) = (p(0) >= high ? motion(p) : p).transpose();
    s.start.row(s.handles[h]) = s.targets.row(static_cast<Index>(h));
  }
  return s;
}

/// A bent strip (planar ARAP): the right end turned by 120 degrees and pulled in.
Scene planar_scene() {
  const Mesh mesh = test::jittered_grid(16, 5, 7);
  return with_end_handles("planar arap", std::make_shared<PlanarArapEnergy>(mesh), 0.0, 16.0, [](const Eigen::VectorXd& p) {
    const Eigen::Vector2d c(8.0, 2.5);
    return Eigen::VectorXd(Eigen::Rotation2Dd(2.1) * (p - c) + c + Eigen::Vector2d(-3.0, 4.0));
  });
}

/// A twisted bar of tets: the far end turned by 100 degrees about the bar's axis.
Eigen::VectorXd twisted(const Eigen::VectorXd& p) {
  const Eigen::Vector3d axis_point(0.0, 0.5, 0.5);
  return Eigen::VectorXd(Eigen::AngleAxisd(1.75, Eigen::Vector3d::UnitX()) * (p - axis_point) + axis_point +
                         Eigen::Vector3d(-0.5, 0.0, 0.3));
}

Scene tet_scene(bool asap) {
  const Mesh bar = tet_box(8, 2, 2, 4.0, 1.0, 1.0);
  std::shared_ptr<const Energy> energy;
  if (asap)
    energy = std::make_shared<VolumeAsapEnergy>(bar);
  else
    energy = std::make_shared<VolumeArapEnergy>(bar);
  return with_end_handles(asap ? "tet asap" : "tet arap", energy, 0.0, 4.0, twisted);
}

/// A torus pulled apart: the far side moved out and up, turned about z.
Scene surface_scene(bool spokes) {
  const Mesh ring = torus(24, 10, 1.0, 0.4);
  std::shared_ptr<const Energy> energy;
  if (spokes)
    energy = std::make_shared<SpokesAndRimsArapEnergy>(ring);
  else
    energy = std::make_shared<SurfaceArapEnergy>(ring);
  return with_end_handles(spokes ? "spokes and rims" : "surface arap", energy, -1.2, 1.2, [](const Eigen::VectorXd& p) {
    return Eigen::VectorXd(Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ()) * p + Eigen::Vector3d(0.8, 0.2, 0.9));
  });
}

/// ARAP parametrisation of a curved patch from a squashed flattening, two pins.
Scene parametrization_scene() {
  const Mesh patch = curved_patch(12, 1.2);
  Scene s;
  s.name = "arap parametrisation";
  s.energy = std::make_shared<ArapParametrizationEnergy>(patch);
  s.start = patch.vertices.leftCols(2);
  s.start.col(1) *= 0.3;  // far from isometric: the local steps have work to do
  s.handles = {0, patch.vertex_count() - 1};
  s.targets.resize(2, 2);
  for (int h = 0; h < 2; ++h) s.targets.row(h) = s.start.row(s.handles[static_cast<size_t>(h)]);
  return s;
}

struct LocalGlobalRun {
  std::unique_ptr<SmoothingNorm> norm;
  std::unique_ptr<EnergyMinimizer> minimizer;
  LocalGlobalResult result;
};

LocalGlobalRun run(const Scene& s, double beta, LocalStep step, int iterations, int sweeps = 1) {
  LocalGlobalRun r;
  SmoothingNormOptions norm_options;
  norm_options.beta = beta;
  r.norm = std::make_unique<SmoothingNorm>(s.energy->mesh(), norm_options);
  r.minimizer = std::make_unique<EnergyMinimizer>(*s.energy, *r.norm, VertexConstraints::hard(s.handles));
  LocalGlobalOptions options;
  options.iterations = iterations;
  options.local_step = step;
  options.sweeps = sweeps;
  r.result = minimize_local_global(*r.minimizer, s.start, s.targets, {}, options);
  return r;
}

std::vector<Scene> projection_scenes() {
  return {planar_scene(), surface_scene(false), tet_scene(false), tet_scene(true), parametrization_scene()};
}

TEST(SiteColouring, NoTwoNeighboursShareAColourAndEverySiteHasOne) {
  for (const Mesh& mesh : {test::jittered_grid(9, 7, 3), tet_box(4, 3, 3), torus(12, 8)}) {
    const SmoothingNorm norm(mesh, {0.3, {}, false});
    const SiteGraph graph = norm.site_graph();
    ASSERT_TRUE(graph);
    const SiteColouring colouring = colour_sites(*graph.couplings, norm.sites());
    std::vector<int> colour(static_cast<size_t>(norm.sites()), -1);
    for (int k = 0; k < colouring.colours(); ++k)
      for (int i = colouring.outer[static_cast<size_t>(k)]; i < colouring.outer[static_cast<size_t>(k) + 1]; ++i) {
        ASSERT_EQ(colour[static_cast<size_t>(colouring.site[static_cast<size_t>(i)])], -1);
        colour[static_cast<size_t>(colouring.site[static_cast<size_t>(i)])] = k;
      }
    const ElementCouplings& C = *graph.couplings;
    for (Index t = 0; t < norm.sites(); ++t) {
      ASSERT_GE(colour[static_cast<size_t>(t)], 0) << t;
      for (int q = C.outer[t]; q < C.outer[t + 1]; ++q)
        EXPECT_NE(colour[static_cast<size_t>(t)], colour[static_cast<size_t>(C.neighbour[static_cast<size_t>(q)])]);
    }
    // Greedy: at most one more colour than the largest number of facet neighbours.
    EXPECT_LE(colouring.colours(), mesh.simplex_size() + 1);
    EXPECT_GE(colouring.colours(), 2);
  }
}

/// After a sweep, the targets of the last colour are each the exact minimiser of J over its own
/// rotation with the others held: turning one by any angle raises J (evaluated independently,
/// by the minimizer's energy).
TEST(CoupledLocalStep, EachUpdateIsTheBestTargetGivenItsNeighbours) {
  const Scene s = planar_scene();
  const SmoothingNorm norm(s.energy->mesh(), {0.3, {}, false});
  const EnergyMinimizer minimizer(*s.energy, norm, VertexConstraints::hard(s.handles));
  Eigen::MatrixXd state = s.start + 0.3 * test::random_matrix(s.start.rows(), 2, 5);
  const CoupledLocalStep step(*s.energy, norm);
  ASSERT_TRUE(step.couples_sites());
  Eigen::MatrixXd targets = minimizer.targets(state);
  const double independent = minimizer.energy_with_targets(state, targets);
  const Eigen::MatrixXd values = times(minimizer.energy_operator(), unknowns_from_positions(*s.energy, state));
  step.sweep(values, state, targets, 1);
  const double coupled = minimizer.energy_with_targets(state, targets);
  EXPECT_LT(coupled, independent * (1 - 1e-3));
  const SiteColouring& colouring = step.colouring();
  const int last = colouring.colours() - 1;
  int checked = 0;
  for (int i = colouring.outer[static_cast<size_t>(last)]; i < colouring.outer[static_cast<size_t>(last) + 1]; i += 7) {
    const Index t = colouring.site[static_cast<size_t>(i)];
    for (const double angle : {-2.0, -0.1, -1e-3, 1e-3, 0.1, 2.0}) {
      Eigen::MatrixXd turned = targets;
      turned.middleRows(2 * t, 2) = Eigen::Rotation2Dd(angle).toRotationMatrix() * targets.middleRows(2 * t, 2);
      EXPECT_GT(minimizer.energy_with_targets(state, turned), coupled) << "element " << t << " angle " << angle;
    }
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

TEST(CoupledLocalStep, DescendsAtEveryStepForEveryEnergyWithProjections) {
  for (const Scene& s : projection_scenes())
    for (const double beta : {0.2, 0.4}) {
      const LocalGlobalRun r = run(s, beta, LocalStep::coupled, 25);
      const std::vector<double>& history = r.result.energy_history;
      ASSERT_EQ(history.size(), 26u) << s.name;
      for (size_t k = 1; k < history.size(); ++k)
        EXPECT_LE(history[k], history[k - 1] * (1 + 1e-12)) << s.name << " beta " << beta << " step " << k;
      EXPECT_LT(history.back(), 0.9 * history.front()) << s.name << " beta " << beta;
      EXPECT_EQ(r.result.increases, 0) << s.name << " beta " << beta;
      EXPECT_EQ(r.result.best_step, 25) << s.name;
      EXPECT_EQ(r.result.local_step, LocalStep::coupled);
    }
}

TEST(CoupledLocalStep, MoreSweepsReachALowerEnergyForTheSameSteps) {
  const Scene s = planar_scene();
  const LocalGlobalRun one = run(s, 0.3, LocalStep::coupled, 10, 1);
  const LocalGlobalRun four = run(s, 0.3, LocalStep::coupled, 10, 4);
  EXPECT_LT(four.result.energy_history.back(), one.result.energy_history.back());
}

TEST(CoupledLocalStep, IsThePapersStepBitForBitAtBetaZero) {
  for (const Scene& s : projection_scenes()) {
    const LocalGlobalRun independent = run(s, 0.0, LocalStep::independent, 6);
    const LocalGlobalRun coupled = run(s, 0.0, LocalStep::coupled, 6, 3);
    EXPECT_EQ(independent.result.energy_history, coupled.result.energy_history) << s.name;
    EXPECT_TRUE(independent.result.result.positions == coupled.result.result.positions) << s.name;
  }
}

TEST(CoupledLocalStep, GivesTheSameBitsForAnyThreadCount) {
  // Large enough that every colour spans several parallel chunks.
  const Mesh strip = test::jittered_grid(64, 24, 11);
  const Scene wide = with_end_handles("wide planar arap", std::make_shared<PlanarArapEnergy>(strip), 0.0, 64.0,
                                      [](const Eigen::VectorXd& p) {
                                        return Eigen::VectorXd(Eigen::Rotation2Dd(1.5) * (p - Eigen::Vector2d(32, 12)) +
                                                               Eigen::Vector2d(20, 30));
                                      });
  for (const Scene& s : {wide, tet_scene(false)}) {
    LocalGlobalRun one, two;
    {
      const ThreadLimit limit(1);
      one = run(s, 0.3, LocalStep::coupled, 8, 2);
    }
    {
      const ThreadLimit limit(2);
      two = run(s, 0.3, LocalStep::coupled, 8, 2);
    }
    EXPECT_TRUE(one.result.result.positions == two.result.result.positions) << s.name;
    EXPECT_EQ(one.result.energy_history, two.result.energy_history) << s.name;
  }
}

TEST(CoupledLocalStep, RefusesEnergiesWithoutProjections) {
  const Scene s = surface_scene(true);
  const SmoothingNorm norm(s.energy->mesh(), {0.2, {}, false});
  EXPECT_THROW(CoupledLocalStep(*s.energy, norm), InvalidArgument);
  EXPECT_THROW(run(s, 0.2, LocalStep::coupled, 2), InvalidArgument);
}

/// The coupled iteration run to its tolerance ends where J is stationary in the targets too:
/// one more sweep moves no target (J is stationary in u after every global step).
TEST(CoupledLocalStep, EndsAtAStationaryPointOfJ) {
  const Scene s = planar_scene();
  SmoothingNormOptions norm_options;
  norm_options.beta = 0.3;
  const SmoothingNorm norm(s.energy->mesh(), norm_options);
  const EnergyMinimizer minimizer(*s.energy, norm, VertexConstraints::hard(s.handles));
  LocalGlobalOptions options;
  options.local_step = LocalStep::coupled;
  options.tolerance = 1e-14;
  options.max_iterations = 3000;
  const LocalGlobalResult r = minimize_local_global(minimizer, s.start, s.targets, {}, options);
  const Eigen::MatrixXd& u = r.result.positions;
  // The targets the run ended with: the residual's c.
  Eigen::MatrixXd values = times(minimizer.energy_operator(), unknowns_from_positions(*s.energy, u));
  Eigen::MatrixXd targets = values - r.result.residual;
  const Eigen::MatrixXd before = targets;
  const CoupledLocalStep step(*s.energy, norm);
  step.sweep(values, u, targets, 1);
  EXPECT_LT((targets - before).cwiseAbs().maxCoeff(), 1e-5);
  // And the gradient in u at the free vertices: E^T W_n r vanishes there.
  const Eigen::MatrixXd gradient = transpose_times(minimizer.energy_operator(), norm.apply(r.result.residual));
  std::set<Index> fixed(s.handles.begin(), s.handles.end());
  double largest = 0;
  for (Index v = 0; v < gradient.rows(); ++v)
    if (!fixed.count(v)) largest = std::max(largest, gradient.row(v).cwiseAbs().maxCoeff());
  EXPECT_LT(largest, 1e-8 * std::max(1.0, r.result.energy));
}

}  // namespace
}  // namespace sqe
