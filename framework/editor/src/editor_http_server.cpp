// The HTTP server of `sqe edit` (cpp-httplib): the page, its API and the session behind them.
// In a shared build this file is the module libsqe_editor_http (editor_server_backend.h).
#include "editor_server_backend.h"

#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "editor_assets.h"
#include "sqe/boundary_surface.h"
#include "sqe/errors.h"
#include "sqe/io/atomic_file.h"
#include "sqe/io/handle_regions.h"
#include "sqe/linear_solver.h"
#include "sqe/version.h"
#ifdef SQE_EDITOR_WITH_RENDER
#include "sqe/render/gltf.h"
#endif

namespace sqe::editor {

using Json = nlohmann::json;

namespace {

/// Equal strings, in time that does not depend on where they differ.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

/// A request refused in words: the page shows `message`.
struct Refused {
  int status;
  std::string message;
};

void reply_json(httplib::Response& res, const Json& body, int status = 200) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

/// "%.17g": the shortest text that reads back as the same double.
std::string exact(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

template <typename T>
void append_bytes(std::string& out, const T* data, size_t count) {
  out.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

/// Pads `out` with zeros to a multiple of 8 bytes (the page views it as a Float64Array).
void align8(std::string& out) {
  while (out.size() % 8) out.push_back('\0');
}

/// [u32 json length][json][pad to 8] then `arrays`: the page's binary replies.
std::string binary_reply(const Json& header, const std::string& arrays) {
  const std::string text = header.dump();
  std::string out;
  const uint32_t length = static_cast<uint32_t>(text.size());
  append_bytes(out, &length, 1);
  out += text;
  align8(out);
  out += arrays;
  return out;
}

Eigen::Vector3d vector3(const Json& j, const char* what) {
  if (!j.is_array() || j.size() != 3) throw Refused{400, std::string(what) + " must be 3 numbers"};
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) throw Refused{400, std::string(what) + " must be 3 numbers"};
    v(i) = j[i].get<double>();
  }
  return v;
}

RigidMotion motion_of(const Json& j) {
  RigidMotion m;
  if (j.contains("translation")) m.translation = vector3(j["translation"], "translation");
  if (j.contains("rotation")) {
    const Json& r = j["rotation"];
    if (!r.is_array() || r.size() != 9) throw Refused{400, "rotation must be 9 numbers (row by row)"};
    for (int i = 0; i < 9; ++i) {
      if (!r[i].is_number()) throw Refused{400, "rotation must be 9 numbers (row by row)"};
      m.rotation(i / 3, i % 3) = r[i].get<double>();
    }
  }
  return m;
}

Json group_json(const HandleGroup& g) {
  Json vertices = Json::array();
  for (Index v : g.vertices) vertices.push_back(v);
  Json rotation = Json::array(), translation = Json::array();
  for (int i = 0; i < 9; ++i) rotation.push_back(g.motion.rotation(i / 3, i % 3));
  for (int i = 0; i < 3; ++i) translation.push_back(g.motion.translation(i));
  const Eigen::RowVectorXd centre = g.base.colwise().mean();
  Json c = Json::array();
  for (Index i = 0; i < centre.size(); ++i) c.push_back(centre(i));
  return Json{{"vertices", vertices}, {"moved", g.moved}, {"source", g.source},
              {"rotation", rotation}, {"translation", translation}, {"centre", c}};
}

struct State {
  EditorSession& session;
  EditorServerOptions options;
  httplib::Server http;
  int port = 0;
  std::string token;
  std::mutex mutex;                     // one request at a time on the session
  std::atomic<uint64_t> newest_frame{0};  // the latest drag asked for
  std::atomic<bool> interrupt{false};     // a newer request ends a settle
  std::string page_id;                  // the page that edits (the last to open)
  FrameField field = FrameField::energy_density;
  std::vector<Index> display_element;   // the element each displayed triangle colours by
  std::optional<BoundarySurface> boundary;  // tets: the surface shown
  EditorFrame last_frame;               // what the page shows (Save writes it as .glb)
  Eigen::MatrixXi display_triangles;    // |F| x 3 in the rest mesh's vertex indices

  State(EditorSession& s, EditorServerOptions o) : session(s), options(std::move(o)) {}

  Json state_json() {
    const Mesh& rest = session.rest();
    Json groups = Json::array();
    for (const HandleGroup& g : session.groups()) groups.push_back(group_json(g));
    const EditorSettings& s = session.settings();
    Eigen::VectorXd lo = rest.vertices.colwise().minCoeff(), hi = rest.vertices.colwise().maxCoeff();
    Json box = Json::array();
    for (Index i = 0; i < lo.size(); ++i) box.push_back(Json::array({lo(i), hi(i)}));
    return Json{{"kind", to_string(session.kind())},
                {"dimension", rest.dimension()},
                {"vertices", rest.vertex_count()},
                {"elements", rest.element_count()},
                {"bounding_box", box},
                {"energies", energy_names(session.kind())},
                {"solvers", linear_solver_names()},
                {"energy", session.energy()},
                {"beta", s.beta},
                {"solver", s.solver},
                {"steps_per_frame", s.steps_per_frame},
                {"groups", groups},
                {"can_undo", session.can_undo()},
                {"can_redo", session.can_redo()},
                {"mesh_path", options.mesh_path}};
  }

  std::string frame_reply(const EditorFrame& frame) {
    std::string arrays;
    const Eigen::MatrixXd& p = frame.positions;
    std::vector<double> positions(static_cast<size_t>(p.size()));
    for (Index v = 0; v < p.rows(); ++v)
      for (Index c = 0; c < p.cols(); ++c) positions[static_cast<size_t>(v * p.cols() + c)] = p(v, c);
    append_bytes(arrays, positions.data(), positions.size());
    std::vector<float> field(static_cast<size_t>(frame.field.size()));
    for (Index e = 0; e < frame.field.size(); ++e) field[static_cast<size_t>(e)] = static_cast<float>(frame.field(e));
    append_bytes(arrays, field.data(), field.size());
    std::vector<uint32_t> flipped(frame.flipped.begin(), frame.flipped.end());
    append_bytes(arrays, flipped.data(), flipped.size());
    last_frame = frame;
    const Json header{{"vertices", p.rows()},
                      {"dimension", p.cols()},
                      {"field_size", field.size()},
                      {"flipped", flipped.size()},
                      {"E_P", frame.integral_energy},
                      {"E_R", frame.variation_energy},
                      {"iterations", frame.iterations},
                      {"settled", frame.settled},
                      {"seconds", frame.seconds},
                      {"factorizations", frame.factorizations},
                      {"can_undo", session.can_undo()},
                      {"can_redo", session.can_redo()}};
    return binary_reply(header, arrays);
  }

  std::string mesh_reply() {
    const Mesh& rest = session.rest();
    std::string arrays;
    std::vector<double> positions(static_cast<size_t>(rest.vertex_count() * 3), 0.0);
    for (Index v = 0; v < rest.vertex_count(); ++v)
      for (Index c = 0; c < rest.dimension(); ++c) positions[static_cast<size_t>(v * 3 + c)] = rest.vertices(v, c);
    append_bytes(arrays, positions.data(), positions.size());
    std::vector<uint32_t> triangles(static_cast<size_t>(display_triangles.size()));
    for (Index f = 0; f < display_triangles.rows(); ++f)
      for (int c = 0; c < 3; ++c) triangles[static_cast<size_t>(f * 3 + c)] = static_cast<uint32_t>(display_triangles(f, c));
    append_bytes(arrays, triangles.data(), triangles.size());
    std::vector<uint32_t> element(display_element.begin(), display_element.end());
    append_bytes(arrays, element.data(), element.size());
    return binary_reply(Json{{"vertices", rest.vertex_count()}, {"triangles", display_triangles.rows()}}, arrays);
  }

  void apply_motions(const Json& motions) {
    if (!motions.is_array()) throw Refused{400, "motions must be a list"};
    for (const Json& m : motions) {
      if (!m.is_object() || !m.contains("group") || !m["group"].is_number_unsigned())
        throw Refused{400, "each motion needs a group index"};
      session.set_motion(m["group"].get<size_t>(), motion_of(m));
    }
  }

  /// The saved handle file: each group's source as a comment, then its explicit lines.
  std::string handle_file() const {
    std::string text = "# sqe edit: " + options.mesh_path + "\n";
    for (const HandleGroup& g : session.groups()) {
      std::string source = g.source;
      for (char& c : source)
        if (c == '\n' || c == '\r') c = ' ';
      text += "# " + std::string(g.moved ? "moved" : "fixed") + " group (" + source + "), " +
              std::to_string(g.vertices.size()) + " vertices\n";
      const Eigen::MatrixXd targets = group_targets(g);
      for (size_t i = 0; i < g.vertices.size(); ++i) {
        text += std::to_string(g.vertices[i]);
        for (Index c = 0; c < targets.cols(); ++c) text += " " + exact(targets(static_cast<Index>(i), c));
        text += "\n";
      }
    }
    return text;
  }

  Json save(const Json& body) {
    namespace fs = std::filesystem;
    const fs::path folder = fs::absolute(options.save_folder).lexically_normal();
    const std::string stem = (folder / options.save_name).string();
    const bool tets = session.kind() == MeshKind::tet;
    const std::string handles = stem + "_handles.txt", run = stem + "_run.json", out = stem + (tets ? ".vtk" : ".obj"),
                      report = stem + "_report.json";
    Json config{{"mesh", fs::absolute(options.mesh_path).lexically_normal().string()},
                {"handles", handles},
                {"out", out},
                {"report", report},
                {"energy", session.energy()},
                {"beta", session.settings().beta},
                {"solver", session.settings().solver}};
    if (session.iterates()) {
      config["tolerance"] = session.settings().tolerance;
      config["max-iterations"] = session.settings().max_iterations;
    }
    {
      OutputFiles files;
      files.add_input(options.mesh_path, "mesh");
      files.write(handles, [&](std::ostream& o) { o << handle_file(); });
      files.write(run, [&](std::ostream& o) { o << config.dump(2) << "\n"; });
      files.commit();
    }
    Json written = Json::array({handles, run});
    if (options.reproduce) {
      options.reproduce(run);
      written.push_back(out);
      written.push_back(report);
    }
    OutputFiles pictures;
    bool any = false;
#ifdef SQE_EDITOR_WITH_RENDER
    if (last_frame.positions.rows() == session.rest().vertex_count() && last_frame.field.size() > 0) {
      const std::string glb = stem + ".glb";
      Mesh shown;
      Eigen::VectorXd values;
      std::vector<Index> flipped;
      if (boundary) {
        shown = boundary->surface;
        for (Index v = 0; v < shown.vertex_count(); ++v) shown.vertices.row(v) = last_frame.positions.row(boundary->vertex(v));
        values = per_boundary_face(*boundary, last_frame.field);
        std::vector<char> inverted(static_cast<size_t>(session.rest().element_count()), 0);
        for (Index t : last_frame.flipped) inverted[static_cast<size_t>(t)] = 1;
        for (Index f = 0; f < boundary->face_count(); ++f)
          if (inverted[static_cast<size_t>(boundary->tet(f))]) flipped.push_back(f);
      } else {
        shown = session.rest();
        shown.vertices = last_frame.positions;
        values = last_frame.field;
        flipped = last_frame.flipped;
      }
      write_gltf(pictures, glb, shown, values, flipped);
      written.push_back(glb);
      any = true;
    }
#endif
    if (body.contains("png")) {
      const std::string data = body["png"].get<std::string>();
      const std::string prefix = "data:image/png;base64,";
      if (data.compare(0, prefix.size(), prefix) != 0) throw Refused{400, "png must be a data:image/png;base64 URL"};
      const std::string bytes = decode_base64(data.substr(prefix.size()));
      if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) throw Refused{400, "png is not a PNG image"};
      const std::string png = stem + ".png";
      pictures.write(png, [&](std::ostream& o) { o.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
      written.push_back(png);
      any = true;
    }
    if (any) pictures.commit();
    return Json{{"written", written}};
  }

  static std::string decode_base64(const std::string& text) {
    auto value = [](char c) -> int {
      if (c >= 'A' && c <= 'Z') return c - 'A';
      if (c >= 'a' && c <= 'z') return c - 'a' + 26;
      if (c >= '0' && c <= '9') return c - '0' + 52;
      if (c == '+') return 62;
      if (c == '/') return 63;
      return -1;
    };
    std::string out;
    unsigned buffer = 0;
    int bits = 0;
    for (char c : text) {
      if (c == '=') break;
      const int v = value(c);
      if (v < 0) throw Refused{400, "png: not base64"};
      buffer = (buffer << 6) | static_cast<unsigned>(v);
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        out.push_back(static_cast<char>((buffer >> bits) & 0xffu));
      }
    }
    return out;
  }
};

/// The displayed triangles of `rest`: itself, or the boundary of a tet mesh in the tet mesh's
/// vertex indices, and the element each colours by.
void display_of(const Mesh& rest, Eigen::MatrixXi& triangles, std::vector<Index>& element,
                std::optional<BoundarySurface>& surface) {
  if (!rest.is_tetrahedral()) {
    triangles = rest.elements;
    element.resize(static_cast<size_t>(rest.element_count()));
    for (Index e = 0; e < rest.element_count(); ++e) element[static_cast<size_t>(e)] = e;
    return;
  }
  surface = boundary_surface(rest);
  const BoundarySurface& boundary = *surface;
  triangles.resize(boundary.face_count(), 3);
  element.resize(static_cast<size_t>(boundary.face_count()));
  for (Index f = 0; f < boundary.face_count(); ++f) {
    for (int c = 0; c < 3; ++c) triangles(f, c) = boundary.vertex(boundary.surface.elements(f, c));
    element[static_cast<size_t>(f)] = boundary.tet(f);
  }
}

/// The server of one session: State (its routes' shared data) and the routes.
class HttpEditorServer final : public EditorServerBackend {
 public:
  HttpEditorServer(EditorSession& session, EditorServerOptions options);
  int port() const override { return state_->port; }
  const std::string& token() const override { return state_->token; }
  std::string url() const override {
    return "http://" + state_->options.host + ":" + std::to_string(state_->port) + "/?token=" + state_->token;
  }
  void run() override { state_->http.listen_after_bind(); }
  void stop() override { state_->http.stop(); }

 private:
  std::unique_ptr<State> state_;
};

HttpEditorServer::HttpEditorServer(EditorSession& session, EditorServerOptions options)
    : state_(std::make_unique<State>(session, std::move(options))) {
  State& s = *state_;
  s.token = s.options.token.empty() ? random_token() : s.options.token;
  display_of(session.rest(), s.display_triangles, s.display_element, s.boundary);
  httplib::Server& http = s.http;
  http.set_payload_max_length(64u << 20);
  http.set_tcp_nodelay(true);  // a frame's reply goes out at once, not after the peer's delayed ACK

  // Every request: the token, and a Host header naming this server (DNS rebinding).
  http.set_pre_routing_handler([&s](const httplib::Request& req, httplib::Response& res) {
    const std::string given = req.has_header("X-Sqe-Token") ? req.get_header_value("X-Sqe-Token")
                              : req.has_param("token")      ? req.get_param_value("token")
                                                            : std::string();
    if (!same_secret(given, s.token)) {
      res.status = 403;
      res.set_content("sqe edit: this request has no valid token (open the URL the program printed)\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    const std::string host = req.get_header_value("Host");
    const std::string port = ":" + std::to_string(s.port);
    if (host != "127.0.0.1" + port && host != "localhost" + port && host != s.options.host + port) {
      res.status = 403;
      res.set_content("sqe edit: unexpected Host header '" + host + "'\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.path.rfind("/api/", 0) == 0 && req.path != "/api/open") {
      const std::string page = req.get_header_value("X-Sqe-Page");
      std::lock_guard<std::mutex> lock(s.mutex);
      if (s.page_id.empty() || !same_secret(page, s.page_id)) {
        reply_json(res, Json{{"error", "another page is editing with this server (reload to take over)"}}, 409);
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Content-Type-Options", "nosniff");
    return httplib::Server::HandlerResponse::Unhandled;
  });

  http.Get("/", [&s](const httplib::Request&, httplib::Response& res) {
    const Asset* page = find_asset("index.html");
    std::string html(page->data, page->size);
    const std::string mark = "@SQE_TOKEN@";
    for (size_t at = html.find(mark); at != std::string::npos; at = html.find(mark, at)) html.replace(at, mark.size(), s.token);
    res.set_content(html, page->content_type);
  });
  http.Get(R"(/static/([A-Za-z.]+))", [](const httplib::Request& req, httplib::Response& res) {
    const Asset* asset = find_asset(req.matches[1]);
    if (!asset || std::string(req.matches[1]) == "index.html") {
      res.status = 404;
      res.set_content("no such file\n", "text/plain");
      return;
    }
    res.set_content(asset->data, asset->size, asset->content_type);
  });

  // The API: JSON in, JSON or a binary frame out; a refused request says why.
  auto api = [&s](const std::string& path, std::function<void(const Json&, httplib::Response&)> handle, bool frame) {
    s.http.Post(path, [&s, handle, frame](const httplib::Request& req, httplib::Response& res) {
      uint64_t ticket = 0;
      if (frame) ticket = ++s.newest_frame;
      s.interrupt = true;  // a settle in progress gives way
      std::lock_guard<std::mutex> lock(s.mutex);
      s.interrupt = false;
      try {
        if (frame && ticket != s.newest_frame) {
          reply_json(res, Json{{"superseded", true}});
          return;
        }
        Json body = req.body.empty() ? Json::object() : Json::parse(req.body);
        if (!body.is_object()) throw Refused{400, "the request body must be a JSON object"};
        handle(body, res);
      } catch (const Refused& r) {
        reply_json(res, Json{{"error", r.message}}, r.status);
      } catch (const Json::exception& e) {
        reply_json(res, Json{{"error", std::string("bad request: ") + e.what()}}, 400);
      } catch (const SolverError& e) {
        reply_json(res, Json{{"error", e.what()}}, 422);
      } catch (const Error& e) {
        reply_json(res, Json{{"error", e.what()}}, 400);
      } catch (const std::exception& e) {
        reply_json(res, Json{{"error", std::string("internal error: ") + e.what()}}, 500);
      }
    });
  };
  http.Post("/api/open", [&s](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.page_id = random_token();
    Json state = s.state_json();
    state["page"] = s.page_id;
    reply_json(res, state);
  });
  http.Get("/api/mesh", [&s](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(s.mutex);
    res.set_content(s.mesh_reply(), "application/octet-stream");
  });
  api("/api/state", [&s](const Json&, httplib::Response& res) { reply_json(res, s.state_json()); }, false);
  api("/api/select", [&s](const Json& body, httplib::Response& res) {
    HandleGroup group;
    if (body.contains("region")) {
      const std::string line = body["region"].get<std::string>();
      if (line.find('\n') != std::string::npos || line.size() > 4096)
        throw Refused{400, "a region is one line of a handle file (at most 4096 characters)"};
      group = parse_group(line, "region", s.session.rest());
    } else {
      if (!body.contains("vertices") || !body["vertices"].is_array()) throw Refused{400, "select needs vertices or a region"};
      std::vector<Index> vertices;
      for (const Json& v : body["vertices"]) {
        if (!v.is_number_integer()) throw Refused{400, "vertices must be integers"};
        const long long i = v.get<long long>();
        if (i < 0 || i >= s.session.rest().vertex_count())
          throw Refused{400, "vertex " + std::to_string(i) + " is out of range (the mesh has " +
                                 std::to_string(s.session.rest().vertex_count()) + " vertices)"};
        vertices.push_back(static_cast<Index>(i));
      }
      group = rest_group(s.session.rest(), vertices, body.value("moved", true), body.value("source", std::string("brush")));
    }
    s.session.add_group(std::move(group));
    reply_json(res, s.state_json());
  }, false);
  api("/api/group", [&s](const Json& body, httplib::Response& res) {
    if (!body.contains("group") || !body["group"].is_number_unsigned()) throw Refused{400, "group needs a group index"};
    const size_t index = body["group"].get<size_t>();
    const std::string op = body.value("op", std::string());
    if (op == "remove") s.session.remove_group(index);
    else if (op == "fixed" || op == "moved") s.session.set_moved(index, op == "moved");
    else throw Refused{400, "group op must be remove, fixed or moved, got '" + op + "'"};
    reply_json(res, s.state_json());
  }, false);
  api("/api/frame", [&s](const Json& body, httplib::Response& res) {
    if (body.contains("field")) s.field = parse_frame_field(body["field"].get<std::string>());
    if (body.contains("motions")) s.apply_motions(body["motions"]);
    if (body.value("commit", false)) s.session.commit_motion();
    res.set_content(s.frame_reply(s.session.update(s.field)), "application/octet-stream");
  }, true);
  api("/api/settle", [&s](const Json& body, httplib::Response& res) {
    if (body.contains("field")) s.field = parse_frame_field(body["field"].get<std::string>());
    const EditorFrame frame = s.session.settle([&s] { return !s.interrupt.load(); }, s.field);
    if (frame.stopped) return reply_json(res, Json{{"stopped", true}});
    res.set_content(s.frame_reply(frame), "application/octet-stream");
  }, false);
  api("/api/settings", [&s](const Json& body, httplib::Response& res) {
    EditorSettings settings = s.session.settings();
    if (body.contains("energy")) settings.energy = body["energy"].get<std::string>();
    if (body.contains("solver")) settings.solver = body["solver"].get<std::string>();
    if (body.contains("steps_per_frame")) settings.steps_per_frame = body["steps_per_frame"].get<int>();
    const bool beta_auto = body.contains("beta") && body["beta"].is_string();
    if (beta_auto && body["beta"].get<std::string>() != "auto") throw Refused{400, "beta must be a number or \"auto\""};
    if (body.contains("beta") && !beta_auto) settings.beta = body["beta"].get<double>();
    s.session.set_settings(settings);
    if (beta_auto) s.session.search_beta();
    reply_json(res, s.state_json());
  }, false);
  api("/api/undo", [&s](const Json&, httplib::Response& res) {
    s.session.undo();
    reply_json(res, s.state_json());
  }, false);
  api("/api/redo", [&s](const Json&, httplib::Response& res) {
    s.session.redo();
    reply_json(res, s.state_json());
  }, false);
  api("/api/save", [&s](const Json& body, httplib::Response& res) { reply_json(res, s.save(body)); }, false);
  api("/api/quit", [&s](const Json&, httplib::Response& res) {
    reply_json(res, Json{{"quit", true}});
    s.http.stop();
  }, false);

  s.port = s.options.port == 0 ? s.http.bind_to_any_port(s.options.host) : (s.http.bind_to_port(s.options.host, s.options.port) ? s.options.port : -1);
  if (s.port <= 0)
    throw Error("sqe edit: cannot listen on " + s.options.host + ":" + std::to_string(s.options.port) +
                " (in use, or not an address of this machine)");
}

}  // namespace

std::unique_ptr<EditorServerBackend> make_http_editor_server(EditorSession& session, EditorServerOptions options) {
  return std::make_unique<HttpEditorServer>(session, std::move(options));
}

}  // namespace sqe::editor

#ifdef SQE_EDITOR_HTTP_MODULE
extern "C" const sqe::editor::EditorHttpModule* sqe_editor_http_module() {
  static const sqe::editor::EditorHttpModule module{sqe::editor::kEditorHttpModuleLayout, SQE_VERSION_STRING,
                                                    sqe::editor::make_http_editor_server};
  return &module;
}
#endif
