// Latency of `sqe edit`: the time from a drag to the new mesh, in process (EditorSession::update)
// and through the program's server (an HTTP frame request with its binary reply, as the page
// sends it), for planar grids of about 10k, 100k and 1M triangles (ASAP; ARAP with 1 and 5 steps
// per frame) and tet boxes of about 10k and 100k tets (ARAP, 1 step); and a handle region added
// (Schur update of the kept factor) against a new factorisation (settle of a fresh problem).
// Medians of the rounds; prints a Markdown table.
//
//   cmake --build build --target sqe_bench_editor && ./build/bench/sqe_bench_editor [--rounds N] [--no-1m]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "sqe/editor/editor_server.h"
#include "sqe/editor/editor_session.h"
#include "sqe/mesh_generators.h"
// Last: <resolv.h>, which httplib includes, defines `_res`, a name Eigen's headers use.
#include <httplib.h>

namespace {

using namespace sqe;
using namespace sqe::editor;
using Clock = std::chrono::steady_clock;

double milliseconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The vertices with coordinate `axis` within `width` of `value`.
std::vector<Index> slab(const Mesh& mesh, int axis, double value, double width) {
  std::vector<Index> v;
  for (Index i = 0; i < mesh.vertex_count(); ++i)
    if (std::abs(mesh.vertices(i, axis) - value) <= width) v.push_back(i);
  return v;
}

RigidMotion motion(int round, int dimension) {
  RigidMotion m;
  const double a = 0.02 * (round % 7);
  m.rotation.topLeftCorner<2, 2>() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  m.translation << 0.01 * round, 0.02 * (round % 3), dimension == 3 ? 0.01 * round : 0.0;
  return m;
}

struct Row {
  std::string mesh, energy;
  Index elements;
  double first_ms, frame_ms, http_ms, small_add_ms, large_add_ms, refactor_ms;
};

/// One mesh and energy: the first frame (factorisation), `rounds` drag frames in process and
/// through HTTP, and a region added vs a fresh factorisation.
Row measure(const std::string& name, const Mesh& mesh, const std::string& energy, int steps, int rounds) {
  EditorSettings settings;
  settings.energy = energy;
  settings.beta = 0.3;
  settings.steps_per_frame = std::max(1, steps);
  EditorSession session(mesh, settings);
  const int d = mesh.dimension();
  const double extent = mesh.vertices.col(0).maxCoeff();
  const double width = extent / std::sqrt(static_cast<double>(mesh.vertex_count())) * 1.5;
  session.add_group(rest_group(mesh, slab(mesh, 0, 0, width), false, "left"));
  session.add_group(rest_group(mesh, slab(mesh, 0, extent, width), true, "right"));
  Row row{name, energy + (steps > 0 ? " " + std::to_string(steps) + "/frame" : ""), mesh.element_count(), 0, 0, 0, 0, 0, 0};
  auto t0 = Clock::now();
  session.update();
  row.first_ms = milliseconds(t0, Clock::now());
  std::vector<double> frames;
  for (int r = 1; r <= rounds; ++r) {
    session.set_motion(1, motion(r, d));
    t0 = Clock::now();
    session.update();
    frames.push_back(milliseconds(t0, Clock::now()));
  }
  row.frame_ms = median(frames);

  {  // The same drags through the server, as the page sends them.
    EditorServer server(session, EditorServerOptions{});
    std::thread serving([&] { server.run(); });
    httplib::Client client("127.0.0.1", server.port());
    client.set_tcp_nodelay(true);
    const httplib::Headers token = {{"X-Sqe-Token", server.token()}};
    auto opened = client.Post("/api/open", token, "{}", "application/json");
    const std::string body = opened->body;
    const size_t at = body.find("\"page\":\"") + 8;
    const httplib::Headers editing = {{"X-Sqe-Token", server.token()}, {"X-Sqe-Page", body.substr(at, 32)}};
    std::vector<double> trips;
    for (int r = 1; r <= rounds; ++r) {
      const RigidMotion m = motion(r + rounds, d);
      char request[256];
      std::snprintf(request, sizeof request,
                    R"({"motions":[{"group":1,"rotation":[%.17g,%.17g,0,%.17g,%.17g,0,0,0,1],"translation":[%.17g,%.17g,%.17g]}]})",
                    m.rotation(0, 0), m.rotation(0, 1), m.rotation(1, 0), m.rotation(1, 1), m.translation(0),
                    m.translation(1), m.translation(2));
      t0 = Clock::now();
      auto reply = client.Post("/api/frame", editing, request, "application/json");
      trips.push_back(milliseconds(t0, Clock::now()));
      if (!reply || reply->status != 200) std::fprintf(stderr, "frame request failed\n");
    }
    row.http_ms = median(trips);
    server.stop();
    serving.join();
  }

  // A brush dab of 10 vertices (within EditOptions::max_extra_unknowns: the Schur update of the
  // kept factor), then a column across the mesh (beyond it: the problem refactorised), then a
  // settle of the linear energy (a fresh problem: analysis and factorisation).
  const std::vector<Index> middle = slab(mesh, 0, extent / 2, width);
  session.add_group(rest_group(mesh, std::vector<Index>(middle.begin(), middle.begin() + 10), false, "dab"));
  t0 = Clock::now();
  session.update();
  row.small_add_ms = milliseconds(t0, Clock::now());
  session.add_group(rest_group(mesh, middle, false, "middle"));
  t0 = Clock::now();
  session.update();
  row.large_add_ms = milliseconds(t0, Clock::now());
  if (steps == 0) {
    t0 = Clock::now();
    session.settle([] { return true; });
    row.refactor_ms = milliseconds(t0, Clock::now());
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 9;
  bool million = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc) rounds = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--no-1m")) million = false;
  }
  std::vector<Row> rows;
  for (int n : {71, 224, 708}) {
    if (n == 708 && !million) continue;
    const Mesh grid = planar_grid(n, n, 1, 1);
    const std::string name = "planar " + std::to_string(2 * n * n / 1000) + "k";
    rows.push_back(measure(name, grid, "asap", 0, rounds));
    rows.push_back(measure(name, grid, "arap", 1, rounds));
    rows.push_back(measure(name, grid, "arap", 5, rounds));
  }
  for (int n : {10, 22}) {
    const Mesh box = tet_box(2 * n, n, n, 2, 1, 1);
    rows.push_back(measure("tets " + std::to_string(box.element_count() / 1000) + "k", box, "arap", 1, rounds));
  }
  std::printf("| mesh | elements | energy | first frame (factorisation) ms | drag frame ms (in process) | drag frame ms (HTTP, as the page) | 10 handle vertices added (Schur) ms | a column added (refactorised) ms | fresh problem (settle) ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    char fresh[32] = "";
    if (r.refactor_ms > 0) std::snprintf(fresh, sizeof fresh, "%.1f", r.refactor_ms);
    std::printf("| %s | %ld | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %s |\n", r.mesh.c_str(), static_cast<long>(r.elements),
                r.energy.c_str(), r.first_ms, r.frame_ms, r.http_ms, r.small_add_ms, r.large_add_ms, fresh);
  }
  return 0;
}
