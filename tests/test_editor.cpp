// The editing session of `sqe edit` and its server, without a browser: every frame equals a fresh
// problem of the same state, handle edits keep the factorisation, settle gives deform_planar's
// bits, undo / redo restore groups, and the server refuses what it must (token, Host, page,
// malformed requests) with a status and a message.
#include <fstream>
#include <thread>

#include "sqe/apps/beta_search.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/volume_deformation.h"
#include "sqe/editor/editor_server.h"
#include "sqe/editor/editor_session.h"
#include "sqe/errors.h"
#include "sqe/linear_solver.h"
#include "sqe/mesh_generators.h"
#include "test_support.h"
// Last: <resolv.h>, which httplib includes, defines `_res`, a name Eigen's headers use.
#include <httplib.h>
#include <nlohmann/json.hpp>

namespace sqe::editor {
namespace {

double max_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).cwiseAbs().maxCoeff(); }

/// The columns i <= 1 (fixed) and i >= nx - 1 (moved) of a (nx + 1) x (ny + 1) grid.
std::vector<Index> column(int nx, int ny, int i) {
  std::vector<Index> v;
  for (int j = 0; j <= ny; ++j) v.push_back(j * (nx + 1) + i);
  return v;
}

PlanarDeformOptions planar_options(const std::string& energy, double beta) {
  PlanarDeformOptions options;
  options.energy = energy;
  options.norm.beta = beta;
  options.solver = parse_registered_solver_config("auto");
  return options;
}

RigidMotion turn_and_shift(double degrees, double dx, double dy) {
  RigidMotion m;
  const double a = degrees * 3.141592653589793 / 180;
  m.rotation.topLeftCorner<2, 2>() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  m.translation << dx, dy, 0;
  return m;
}

TEST(HandleGroups, MovedGroupsTurnAboutTheirCentroidAndNewGroupsTakeTheirVertices) {
  const Mesh mesh = planar_grid(4, 2, 4, 2);  // vertex (i, j) = 5 j + i at (i, j)
  std::vector<HandleGroup> groups;
  add_group(groups, rest_group(mesh, {4, 9, 14}, true, "right"));
  groups[0].motion = turn_and_shift(90, 1, 0);
  const Eigen::MatrixXd t = group_targets(groups[0]);  // centre (4, 1): (4, 0) -> (5, 1) + (1, 0)
  EXPECT_NEAR(t(0, 0), 6, 1e-15);
  EXPECT_NEAR(t(0, 1), 1, 1e-15);
  EXPECT_NEAR(t(2, 0), 4, 1e-15);
  add_group(groups, rest_group(mesh, {14, 13}, false, "corner"));
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].vertices, (std::vector<Index>{4, 9}));
  EXPECT_NEAR(group_targets(groups[0])(0, 0), 6, 1e-15);  // the rest keeps its targets
  const HandleSet set = handle_set(groups, 2);
  EXPECT_EQ(set.vertices, (std::vector<Index>{4, 9, 13, 14}));
  EXPECT_THROW(rest_group(mesh, {15}, true, "x"), InvalidArgument);
  RigidMotion skew;
  skew.rotation(0, 1) = 0.5;
  EXPECT_THROW(check_motion(skew, 2), InvalidArgument);
  RigidMotion lift;
  lift.translation.z() = 1;
  EXPECT_THROW(check_motion(lift, 2), InvalidArgument);
  EXPECT_NO_THROW(check_motion(lift, 3));
}

TEST(HandleGroups, ReadGroupsMakesOneGroupPerRegionLineAndPerRunOfExplicitLines) {
  const Mesh mesh = planar_grid(4, 2, 4, 2);
  const std::string path = test::temp_path("editor_groups.txt");
  std::ofstream(path) << "# two regions and two explicit lines\nfixed box 0 0 0 2\n7 1.5 1.25\n8 2.5 1.25\n"
                         "moved box 4 0 4 2 translate 1 0\n";
  const std::vector<HandleGroup> groups = read_groups(path, mesh);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].vertices, (std::vector<Index>{0, 5, 10}));
  EXPECT_FALSE(groups[0].moved);
  EXPECT_EQ(groups[1].vertices, (std::vector<Index>{7, 8}));
  EXPECT_DOUBLE_EQ(groups[1].base(0, 0), 1.5);
  EXPECT_TRUE(groups[2].moved);
  EXPECT_DOUBLE_EQ(groups[2].base(0, 0), 5);  // the line's own motion is its base
  std::ofstream(path) << "fixed box 0 0\n";
  EXPECT_THROW(read_groups(path, mesh), ParseError);
}

TEST(EditorSession, FramesEqualAFreshDeformationAndEditsKeepTheFactorisation) {
  const int nx = 16, ny = 8;
  const Mesh mesh = planar_grid(nx, ny, 2, 1);
  EditorSettings settings;
  settings.beta = 0.3;
  EditorSession session(mesh, settings);
  EXPECT_EQ(session.energy(), "asap");
  EXPECT_THROW(session.update(), InvalidArgument);  // no handles yet
  session.add_group(rest_group(mesh, column(nx, ny, 0), false, "left"));
  session.add_group(rest_group(mesh, column(nx, ny, nx), true, "right"));
  session.set_motion(1, turn_and_shift(20, 0.2, 0.3));
  EditorFrame a = session.update();
  EXPECT_TRUE(a.settled);
  EXPECT_EQ(a.factorizations, 1);
  EXPECT_EQ(a.positions, deform_planar(mesh, session.handles(), planar_options("asap", 0.3)).result.positions);

  session.set_motion(1, turn_and_shift(-30, 0.1, -0.2));  // new targets: back-substitution
  EditorFrame b = session.update();
  EXPECT_EQ(b.factorizations, 1);
  EXPECT_LT(max_difference(b.positions, deform_planar(mesh, session.handles(), planar_options("asap", 0.3)).result.positions), 1e-12);

  session.add_group(rest_group(mesh, column(nx, ny, nx / 2), false, "middle"));  // Schur update
  EditorFrame c = session.update();
  EXPECT_EQ(c.factorizations, 1);
  EXPECT_FALSE(c.settled);
  const Eigen::MatrixXd fresh = deform_planar(mesh, session.handles(), planar_options("asap", 0.3)).result.positions;
  EXPECT_LT(max_difference(c.positions, fresh), 1e-10);
  EditorFrame settled = session.settle([] { return true; });
  EXPECT_TRUE(settled.settled);
  EXPECT_EQ(settled.positions, fresh);  // the same bits as the batch program's solve

  ASSERT_TRUE(session.undo());  // the middle column goes again
  EXPECT_EQ(session.groups().size(), 2u);
  EXPECT_LT(max_difference(session.update().positions, b.positions), 1e-10);
  ASSERT_TRUE(session.redo());
  EXPECT_EQ(session.groups().size(), 3u);

  EXPECT_THROW(session.set_settings({"asap", 1.0}), InvalidArgument);
  EXPECT_THROW(session.set_settings({"no-such-energy", 0.3}), InvalidArgument);
  EditorSettings bad_solver = session.settings();
  bad_solver.solver = "no-such-solver";
  EXPECT_THROW(session.set_settings(bad_solver), InvalidArgument);
  EXPECT_EQ(session.settings().beta, 0.3);  // nothing changed
}

TEST(EditorSession, ARemovalThatFreesTheKernelIsRefusedAndRolledBack) {
  const int nx = 8, ny = 4;
  const Mesh mesh = planar_grid(nx, ny, 2, 1);
  EditorSession session(mesh, {});
  session.add_group(rest_group(mesh, {0}, false, "one vertex"));
  session.add_group(rest_group(mesh, {nx}, true, "another"));
  session.update();
  session.remove_group(1);  // one vertex cannot fix ASAP's similarities
  EXPECT_THROW(session.update(), InvalidArgument);
  EXPECT_EQ(session.groups().size(), 2u);  // rolled back to what was solved
  EXPECT_NO_THROW(session.update());
}

TEST(EditorSession, LocalGlobalFramesRunTheirStepsAndSettleMatchesTheBatchRun) {
  const int nx = 12, ny = 6;
  const Mesh mesh = planar_grid(nx, ny, 2, 1);
  EditorSettings settings;
  settings.energy = "arap";
  settings.beta = 0.2;
  settings.steps_per_frame = 2;
  EditorSession session(mesh, settings);
  session.add_group(rest_group(mesh, column(nx, ny, 0), false, "left"));
  session.add_group(rest_group(mesh, column(nx, ny, nx), true, "right"));
  session.set_motion(1, turn_and_shift(40, -0.2, 0.4));
  const EditorFrame frame = session.update(FrameField::isometric);
  EXPECT_EQ(frame.iterations, 2);
  EXPECT_FALSE(frame.settled);
  EXPECT_EQ(frame.field.size(), mesh.element_count());
  EXPECT_GE(frame.field.minCoeff(), 1 - 1e-12);  // isometric distortion >= 1

  const EditorFrame stopped = session.settle([] { return false; });
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(session.positions(), frame.positions);  // nothing adopted

  PlanarDeformOptions options = planar_options("arap", 0.2);
  options.iteration.tolerance = settings.tolerance;
  options.iteration.max_iterations = settings.max_iterations;
  const PlanarDeformResult batch = deform_planar(mesh, session.handles(), options);
  const EditorFrame settled = session.settle([] { return true; });
  EXPECT_EQ(settled.positions, batch.result.positions);
  EXPECT_EQ(settled.iterations, batch.iterations);
}

TEST(EditorSession, BetaAutoIsTheBetaOfTheProgramsSearch) {
  const int nx = 16, ny = 4;
  const Mesh mesh = planar_grid(nx, ny, 4, 1);
  EditorSession session(mesh, {});
  session.add_group(rest_group(mesh, column(nx, ny, 0), false, "left"));
  session.add_group(rest_group(mesh, column(nx, ny, nx), true, "right"));
  session.set_motion(1, turn_and_shift(150, -1.5, 1.0));  // folds at beta 0
  const double beta = session.search_beta();
  EXPECT_EQ(session.settings().beta, beta);
  EXPECT_EQ(beta, deform_planar_auto_beta(mesh, session.handles(), planar_options("asap", 0)).search.beta);
  EXPECT_GT(beta, 0);
}

TEST(EditorSession, TetMeshesDeformTheirVolume) {
  const Mesh tets = tet_box(4, 2, 2, 2, 1, 1);
  EditorSession session(tets, {});
  EXPECT_EQ(session.energy(), "arap");
  std::vector<Index> left, right;
  for (Index v = 0; v < tets.vertex_count(); ++v) {
    if (tets.vertices(v, 0) < 1e-12) left.push_back(v);
    if (tets.vertices(v, 0) > 2 - 1e-12) right.push_back(v);
  }
  session.add_group(rest_group(tets, left, false, "left"));
  session.add_group(rest_group(tets, right, true, "right"));
  RigidMotion lift;
  lift.translation << 0, 0, 0.3;
  session.set_motion(1, lift);
  const EditorFrame settled = session.settle([] { return true; });
  VolumeDeformOptions options;
  options.solver = parse_registered_solver_config("auto");
  HandleSet none;
  none.positions.resize(0, 3);
  EXPECT_EQ(settled.positions, deform_volume(tets, session.handles(), none, options).result.positions);
  EXPECT_THROW(session.search_beta(), InvalidArgument);
}

/// An EditorServer on a free port, serving on its own thread while the test runs.
struct RunningServer {
  EditorSession session;
  EditorServer server;
  std::thread thread;
  RunningServer(const Mesh& mesh, const EditorServerOptions& options) : session(mesh, {}), server(session, options) {
    thread = std::thread([this] { server.run(); });
  }
  ~RunningServer() {
    server.stop();
    thread.join();
  }
};

TEST(EditorServer, RefusesRequestsWithoutTheTokenOrFromAnotherPageOrMalformed) {
  const Mesh mesh = planar_grid(8, 4, 2, 1);
  EditorServerOptions options;
  options.mesh_path = "grid.obj";
  options.save_folder = test::temp_path("");
  RunningServer running(mesh, options);
  httplib::Client client("127.0.0.1", running.server.port());
  const std::string token = running.server.token();
  EXPECT_EQ(token.size(), 32u);

  EXPECT_EQ(client.Get("/")->status, 403);
  EXPECT_EQ(client.Get(("/?token=" + std::string(32, '0')).c_str())->status, 403);
  auto page = client.Get(("/?token=" + token).c_str());
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find(token), std::string::npos);  // the page carries its token
  EXPECT_EQ(client.Get(("/static/three.min.js?token=" + token).c_str())->status, 200);
  EXPECT_EQ(client.Get(("/static/nothing.js?token=" + token).c_str())->status, 404);
  httplib::Headers spoofed = {{"X-Sqe-Token", token}, {"Host", "attacker.example:80"}};
  EXPECT_EQ(client.Get("/", spoofed)->status, 403);  // DNS rebinding

  httplib::Headers with_token = {{"X-Sqe-Token", token}};
  EXPECT_EQ(client.Post("/api/state", with_token, "{}", "application/json")->status, 409);  // no page opened
  auto opened = client.Post("/api/open", with_token, "{}", "application/json");
  ASSERT_EQ(opened->status, 200);
  const std::string page_id = nlohmann::json::parse(opened->body)["page"];
  httplib::Headers editing = {{"X-Sqe-Token", token}, {"X-Sqe-Page", page_id}};
  auto refused = [&](const char* path, const std::string& body, int status, const std::string& words) {
    auto r = client.Post(path, editing, body, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, status) << path << " " << body;
    EXPECT_NE(r->body.find(words), std::string::npos) << r->body;
  };
  refused("/api/select", "{not json", 400, "bad request");
  refused("/api/select", "[1, 2]", 400, "JSON object");
  refused("/api/select", R"({"vertices": [0, 45]})", 400, "vertex 45 is out of range");
  refused("/api/select", R"({"region": "fixed box 0 0"})", 400, "region:1");
  refused("/api/frame", "{}", 400, "no handles yet");
  refused("/api/group", R"({"group": 3, "op": "remove"})", 400, "no handle group 3");
  refused("/api/settings", R"({"beta": 1.5})", 400, "beta must be in [0, 1)");
  refused("/api/settings", R"({"solver": "nope"})", 400, "nope");
  refused("/api/settings", R"({"beta": "sometimes"})", 400, "auto");
  EXPECT_EQ(client.Post("/api/select", editing, R"({"region": "fixed box 0 0 0.1 1"})", "application/json")->status, 200);
  EXPECT_EQ(client.Post("/api/select", editing, R"({"vertices": [8, 17, 26, 35, 44]})", "application/json")->status, 200);
  refused("/api/frame", R"({"motions": [{"group": 1, "rotation": [1, 1, 0, 0, 1, 0, 0, 0, 1]}]})", 400, "not a rotation");
  refused("/api/frame", R"({"motions": [{"group": 1, "translation": [0, 0, 1]}]})", 400, "in the plane");
  auto frame = client.Post("/api/frame", editing, R"({"motions": [{"group": 1, "translation": [0.5, 0, 0]}]})", "application/json");
  ASSERT_EQ(frame->status, 200);
  EXPECT_EQ(frame->get_header_value("Content-Type"), "application/octet-stream");

  // Another page opens: the first one's requests are refused from then on.
  client.Post("/api/open", with_token, "{}", "application/json");
  refused("/api/state", "{}", 409, "another page");
}

}  // namespace
}  // namespace sqe::editor
