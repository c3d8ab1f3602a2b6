// The energy registry: the built-ins registered by kind like a user's, lookups whose errors name
// what exists, options checked against their ranges, and a user's energy reaching the planar,
// surface and tet pipelines and --beta auto through its name alone.
#include <gtest/gtest.h>

#include "sqe/apps/beta_search.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/apps/volume_deformation.h"
#include "sqe/energies/gradient_field.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energies/volume_arap.h"
#include "sqe/energy_registry.h"
#include "sqe/errors.h"
#include "test_support.h"

namespace sqe {
namespace {

using Names = std::vector<std::string>;

/// Registers `description` for the test's lifetime.
class Registered {
 public:
  explicit Registered(EnergyDescription description) : name_(description.name), kind_(description.mesh_kind) {
    register_energy(std::move(description));
  }
  ~Registered() { unregister_energy(name_, kind_); }
  Registered(const Registered&) = delete;
  Registered& operator=(const Registered&) = delete;

 private:
  std::string name_;
  MeshKind kind_;
};

/// `E` on the mesh, registered as `name` for `kind`.
template <class E>
EnergyDescription same_as(const std::string& name, MeshKind kind, EnergySolve solve) {
  EnergyDescription d;
  d.name = name;
  d.mesh_kind = kind;
  d.solve = solve;
  d.make = [](const Mesh& mesh, const EnergyParameters&) -> std::unique_ptr<Energy> { return std::make_unique<E>(mesh); };
  return d;
}

/// Poisson with the target s I on every triangle, s the option "scale" in [0.1, 10].
EnergyDescription scaled_poisson() {
  EnergyDescription d;
  d.name = "scaled-poisson";
  d.summary = "fit every gradient to s I";
  d.options = {{"scale", "the factor s", 1.0, 0.1, 10.0}};
  d.make = [](const Mesh& mesh, const EnergyParameters& p) -> std::unique_ptr<Energy> {
    Eigen::MatrixXd target(2 * mesh.element_count(), 2);
    for (Index t = 0; t < mesh.element_count(); ++t) target.middleRows(2 * t, 2) = p.at("scale") * Eigen::Matrix2d::Identity();
    return std::make_unique<PoissonEnergy>(mesh, target);
  };
  return d;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no InvalidArgument)";
}

HandleSet bar_handles(const Mesh& mesh, double lift) {
  HandleSet h;
  h.vertices = {0, 8, 54, 62};  // the corners of a 8 x 6 grid
  h.positions.resize(4, 2);
  for (int k = 0; k < 4; ++k) h.positions.row(k) = mesh.vertices.row(h.vertices[k]);
  h.positions(1, 1) += lift;
  h.positions(3, 1) += lift;
  return h;
}

TEST(EnergyRegistry, BuiltinsAreRegisteredByKind) {
  EXPECT_EQ(energy_names(MeshKind::planar), (Names{"asap", "larap", "arap", "poisson", "laplacian"}));
  EXPECT_EQ(energy_names(MeshKind::surface), (Names{"arap", "arap-spokes", "laplacian"}));
  EXPECT_EQ(energy_names(MeshKind::tet), (Names{"arap", "asap"}));
  EXPECT_EQ(energy_names(), (Names{"asap", "larap", "arap", "poisson", "laplacian", "arap-spokes"}));
  EXPECT_EQ(find_energy("arap", MeshKind::planar).solve, EnergySolve::local_global);
  EXPECT_EQ(find_energy("asap", MeshKind::planar).solve, EnergySolve::linear);
  EXPECT_EQ(find_energy("asap", MeshKind::tet).solve, EnergySolve::local_global);
  EXPECT_EQ(find_energy("laplacian", MeshKind::surface).discretisation, Discretisation::per_vertex);
  EXPECT_EQ(default_energy(MeshKind::planar), "asap");
  EXPECT_EQ(default_energy(MeshKind::surface), "arap");
  EXPECT_EQ(default_energy(MeshKind::tet), "arap");
  EXPECT_EQ(mesh_kind_of(planar_grid(2, 2)), MeshKind::planar);
  EXPECT_EQ(mesh_kind_of(tet_box(1, 1, 1)), MeshKind::tet);
  EXPECT_EQ(mesh_kind_of(uv_sphere(4, 6)), MeshKind::surface);
}

TEST(EnergyRegistry, LookupErrorsNameWhatExists) {
  EXPECT_EQ(message_of([] { find_energy("asp", MeshKind::planar); }),
            "unknown energy 'asp'; known energies: asap, larap, arap, poisson, laplacian, arap-spokes");
  EXPECT_EQ(message_of([] { find_energy("arap-spokes", MeshKind::planar); }),
            "energy 'arap-spokes' is for surface meshes, not planar meshes; planar meshes take: asap, larap, arap, "
            "poisson, laplacian");
  EXPECT_EQ(message_of([] { find_energy("asap", MeshKind::surface); }),
            "energy 'asap' is for planar and tet meshes, not surface meshes; surface meshes take: arap, arap-spokes, "
            "laplacian");
}

TEST(EnergyRegistry, ChoicesAndOptionsAreChecked) {
  const Registered scaled(scaled_poisson());
  const EnergyChoice choice = parse_energy_choice("scaled-poisson:scale=2.5");
  EXPECT_EQ(choice.name, "scaled-poisson");
  EXPECT_EQ(choice.given, (EnergyParameters{{"scale", 2.5}}));
  const EnergyDescription d = find_energy("scaled-poisson", MeshKind::planar);
  EXPECT_EQ(resolve_energy_parameters(d, {}), (EnergyParameters{{"scale", 1.0}}));
  EXPECT_EQ(message_of([&] { resolve_energy_parameters(d, {{"scale", 20}}); }),
            "energy 'scaled-poisson': scale must be in [0.1, 10], got 20");
  EXPECT_EQ(message_of([&] { resolve_energy_parameters(d, {{"size", 1}}); }),
            "energy 'scaled-poisson' has no option 'size'; its options: scale");
  EXPECT_EQ(message_of([] { resolve_energy_parameters(find_energy("asap", MeshKind::planar), {{"size", 1}}); }),
            "energy 'asap' has no option 'size' (it has none)");
  EXPECT_EQ(message_of([] { parse_energy_choice("x:scale"); }), "energy 'x:scale': 'scale' is not key=value");
  EXPECT_EQ(message_of([] { parse_energy_choice("x:scale=big"); }), "energy 'x:scale=big': scale needs a finite number, got 'big'");
  EXPECT_EQ(message_of([] { parse_energy_choice("x:a=1,a=2"); }), "energy 'x:a=1,a=2': a is given twice");
  EXPECT_EQ(message_of([] { parse_energy_choice(":a=1"); }), "energy ':a=1': no name before the options");
  EXPECT_EQ(d.options.front().describe(), "scale: the factor s, a number in [0.1, 10], default 1");
}

TEST(EnergyRegistry, RegistrationRefusesWhatAConfigCannotSpell) {
  EnergyDescription d = scaled_poisson();
  for (const char* bad : {"", "a b", "a:b", "a,b", "a=b"}) {
    d.name = bad;
    EXPECT_THROW(register_energy(d), InvalidArgument) << bad;
  }
  d = scaled_poisson();
  d.options.front().key = "beta";  // the compare spec's own key
  EXPECT_THROW(register_energy(d), InvalidArgument);
  d = scaled_poisson();
  d.options.front().default_value = 20;
  EXPECT_EQ(message_of([&] { register_energy(d); }), "energy 'scaled-poisson': the default of scale must be in [0.1, 10], got 20");
  d = scaled_poisson();
  d.options.front().integer = true;
  d.options.front().default_value = 1.5;
  EXPECT_THROW(register_energy(d), InvalidArgument);
  d = scaled_poisson();
  d.make = nullptr;
  EXPECT_THROW(register_energy(d), InvalidArgument);
  EXPECT_FALSE(is_energy_name("scaled-poisson"));
}

TEST(EnergyRegistry, AUsersEnergyRunsThroughThePlanarPipelineByName) {
  const Registered scaled(scaled_poisson());
  const Mesh mesh = test::jittered_grid(8, 6, 5);
  const HandleSet handles = bar_handles(mesh, 1.0);
  PlanarDeformOptions poisson;
  poisson.energy = "poisson";
  poisson.norm.beta = 0.3;
  PlanarDeformOptions options = poisson;
  options.energy = "scaled-poisson";
  const PlanarDeformResult same = deform_planar(mesh, handles, options);
  EXPECT_EQ(same.result.positions, deform_planar(mesh, handles, poisson).result.positions);  // s = 1 is poisson
  options.energy_parameters = {{"scale", 2.0}};
  const PlanarDeformResult grown = deform_planar(mesh, handles, options);
  EXPECT_GT((grown.result.positions - same.result.positions).norm(), 1.0);
  options.energy_parameters = {{"scale", 0.0}};
  EXPECT_THROW(deform_planar(mesh, handles, options), InvalidArgument);

  // --beta auto over the same energy: a linear energy's chosen trial is the plain run at its beta.
  options.energy_parameters = {{"scale", 2.0}};
  const PlanarBetaSearch found = deform_planar_auto_beta(mesh, handles, options);
  ASSERT_FALSE(found.search.trials.empty());
  options.norm.beta = found.search.beta;
  EXPECT_LT((found.result.result.positions - deform_planar(mesh, handles, options).result.positions).cwiseAbs().maxCoeff(),
            1e-9);
}

TEST(EnergyRegistry, ALocalGlobalEnergyIteratesOnEveryKindOfMesh) {
  // The built-in classes under new names: the pipelines must run them exactly as the built-ins.
  const Registered planar(same_as<PlanarArapEnergy>("arap-copy", MeshKind::planar, EnergySolve::local_global));
  const Registered surface(same_as<SurfaceArapEnergy>("arap-copy", MeshKind::surface, EnergySolve::local_global));
  const Registered tet(same_as<VolumeAsapEnergy>("asap-copy", MeshKind::tet, EnergySolve::local_global));

  const Mesh mesh = test::jittered_grid(8, 6, 2);
  PlanarDeformOptions arap;
  arap.energy = "arap";
  arap.norm.beta = 0.2;
  arap.iteration.iterations = 4;
  PlanarDeformOptions copy = arap;
  copy.energy = "arap-copy";
  const PlanarDeformResult a = deform_planar(mesh, bar_handles(mesh, 2.0), arap);
  const PlanarDeformResult b = deform_planar(mesh, bar_handles(mesh, 2.0), copy);
  EXPECT_EQ(b.iterations, 4);
  EXPECT_EQ(a.result.positions, b.result.positions);
  EXPECT_EQ(a.energy_history, b.energy_history);

  const Mesh sphere = uv_sphere(6, 10);
  HandleSet hard;
  hard.vertices = {0, 1};
  hard.positions = sphere.vertices({0, 1}, Eigen::all);
  hard.positions(1, 2) += 0.3;
  SurfaceDeformOptions surface_arap;
  surface_arap.iteration.iterations = 3;
  SurfaceDeformOptions surface_copy = surface_arap;
  surface_copy.energy = "arap-copy";
  EXPECT_EQ(deform_surface(sphere, hard, {}, surface_arap).result.positions,
            deform_surface(sphere, hard, {}, surface_copy).result.positions);

  const Mesh box = tet_box(3, 2, 2);
  HandleSet pins;
  pins.vertices = {0, box.vertex_count() - 1};
  pins.positions = box.vertices(pins.vertices, Eigen::all);
  pins.positions(1, 0) += 0.5;
  VolumeDeformOptions volume_asap;
  volume_asap.energy = "asap";
  volume_asap.iteration.iterations = 3;
  VolumeDeformOptions volume_copy = volume_asap;
  volume_copy.energy = "asap-copy";
  EXPECT_EQ(deform_volume(box, pins, {}, volume_asap).result.positions,
            deform_volume(box, pins, {}, volume_copy).result.positions);
  volume_copy.energy = "arap-copy";  // registered for planar and surface meshes only
  EXPECT_THROW(deform_volume(box, pins, {}, volume_copy), InvalidArgument);
}

}  // namespace
}  // namespace sqe
