// Which states a local/global run evaluates (LocalGlobalOptions::evaluate_every_iteration):
// for every registered local/global energy on every kind of mesh, both local steps, beta 0 and
// 0.2, a fixed number of steps and a tolerance, the default run returns the same bits as the run
// that evaluates every state, and its energy_history holds the steps the documented rule names,
// each entry the every-state run's entry of that step.
#include <gtest/gtest.h>

#include <numeric>

#include "sqe/apps/parametrization.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/apps/volume_deformation.h"
#include "sqe/energy_registry.h"
#include "sqe/mesh_generators.h"
#include "test_support.h"

namespace sqe {
namespace {

constexpr int kSteps = 6;

/// The steps the rule evaluates: the start and the last only for a fixed number of steps at
/// beta 0 (a descent method, nothing reading the states in between), every step otherwise.
std::vector<int> expected_steps(double beta, bool fixed, int iterations) {
  if (fixed && beta == 0.0) return {0, iterations};
  std::vector<int> every(static_cast<size_t>(iterations) + 1);
  std::iota(every.begin(), every.end(), 0);
  return every;
}

/// `rule` (the default) against `every` (evaluate_every_iteration = true) of the same run.
void expect_same_run(const SolveSummary& rule, const SolveSummary& every, double beta, bool fixed,
                     const std::string& what) {
  EXPECT_EQ(rule.result.positions, every.result.positions) << what;
  EXPECT_EQ(rule.result.element_energy, every.result.element_energy) << what;
  EXPECT_EQ(rule.result.energy, every.result.energy) << what;
  EXPECT_EQ(rule.iterations, every.iterations) << what;
  EXPECT_EQ(rule.best_step, every.best_step) << what;
  EXPECT_EQ(rule.fitted_objective, every.fitted_objective) << what;
  ASSERT_EQ(every.energy_history_steps, expected_steps(beta, false, every.iterations)) << what;
  ASSERT_EQ(rule.energy_history_steps, expected_steps(beta, fixed, rule.iterations)) << what;
  ASSERT_EQ(rule.energy_history.size(), rule.energy_history_steps.size()) << what;
  for (size_t k = 0; k < rule.energy_history.size(); ++k)
    EXPECT_EQ(rule.energy_history[k], every.energy_history[static_cast<size_t>(rule.energy_history_steps[k])])
        << what << " entry " << k;
}

/// Runs `deform(options)` with and without every state evaluated for both local steps (the
/// coupled one where the energy projects targets), both betas and both stopping rules.
template <class Options, class Deform>
void expect_rule_for(const std::string& what, Options options, bool projects, Deform deform) {
  for (const double beta : {0.0, 0.2})
    for (const bool coupled : {false, true})
      for (const bool fixed : {true, false}) {
        if (coupled && !projects) continue;
        options.norm.beta = beta;
        options.iteration.local_step = coupled ? LocalStep::coupled : LocalStep::independent;
        options.iteration.iterations = fixed ? kSteps : -1;
        options.iteration.tolerance = 1e-4;
        options.iteration.max_iterations = kSteps;
        options.iteration.evaluate_every_iteration = false;
        const SolveSummary rule = deform(options);
        options.iteration.evaluate_every_iteration = true;
        const SolveSummary every = deform(options);
        expect_same_run(rule, every, beta, fixed,
                        what + " beta " + std::to_string(beta) + (coupled ? " coupled" : " independent") +
                            (fixed ? " fixed" : " tolerance"));
      }
}

bool projects_targets(const std::string& name, MeshKind kind, const Mesh& mesh) {
  return make_energy(find_energy(name, kind), mesh)->has_target_projection();
}

TEST(EnergyEvaluation, PlanarEnergiesReturnTheSameBitsWithTheStatesTheRuleNames) {
  const Mesh mesh = test::jittered_grid(8, 6, 2);
  HandleSet handles;
  handles.vertices = {0, 8, 54, 62};  // the corners of the 8 x 6 grid, the right ones lifted
  handles.positions = mesh.vertices(handles.vertices, Eigen::all);
  handles.positions(1, 1) += 2.0;
  handles.positions(3, 1) += 2.0;
  int iterating = 0;
  for (const EnergyDescription& d : registered_energies()) {
    if (d.mesh_kind != MeshKind::planar || d.solve != EnergySolve::local_global) continue;
    ++iterating;
    PlanarDeformOptions options;
    options.energy = d.name;
    expect_rule_for("planar " + d.name, options, projects_targets(d.name, MeshKind::planar, mesh),
                    [&](const PlanarDeformOptions& o) -> SolveSummary { return deform_planar(mesh, handles, o); });
  }
  EXPECT_GE(iterating, 1);
}

TEST(EnergyEvaluation, SurfaceEnergiesReturnTheSameBitsWithTheStatesTheRuleNames) {
  const Mesh sphere = uv_sphere(6, 10);
  HandleSet hard;
  hard.vertices = {0, 1};
  hard.positions = sphere.vertices(hard.vertices, Eigen::all);
  hard.positions(1, 2) += 0.3;
  int iterating = 0;
  for (const EnergyDescription& d : registered_energies()) {
    if (d.mesh_kind != MeshKind::surface || d.solve != EnergySolve::local_global) continue;
    ++iterating;
    SurfaceDeformOptions options;
    options.energy = d.name;
    expect_rule_for("surface " + d.name, options, projects_targets(d.name, MeshKind::surface, sphere),
                    [&](const SurfaceDeformOptions& o) -> SolveSummary { return deform_surface(sphere, hard, {}, o); });
  }
  EXPECT_GE(iterating, 2);
}

TEST(EnergyEvaluation, TetEnergiesReturnTheSameBitsWithTheStatesTheRuleNames) {
  const Mesh box = tet_box(3, 2, 2);
  HandleSet pins;
  pins.vertices = {0, box.vertex_count() - 1};
  pins.positions = box.vertices(pins.vertices, Eigen::all);
  pins.positions(1, 0) += 0.5;
  int iterating = 0;
  for (const EnergyDescription& d : registered_energies()) {
    if (d.mesh_kind != MeshKind::tet || d.solve != EnergySolve::local_global) continue;
    ++iterating;
    VolumeDeformOptions options;
    options.energy = d.name;
    expect_rule_for("tet " + d.name, options, projects_targets(d.name, MeshKind::tet, box),
                    [&](const VolumeDeformOptions& o) -> SolveSummary { return deform_volume(box, pins, {}, o); });
  }
  EXPECT_GE(iterating, 2);
}

TEST(EnergyEvaluation, ArapParametrisationReturnsTheSameBitsWithTheStatesTheRuleNames) {
  const Mesh patch = curved_patch(8, 0.6);
  ParametrizeOptions options;
  options.method = ParametrizeMethod::arap;
  expect_rule_for("arap parametrisation", options, true,
                  [&](const ParametrizeOptions& o) -> SolveSummary { return parametrize(patch, nullptr, o); });
}

}  // namespace
}  // namespace sqe
