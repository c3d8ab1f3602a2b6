// EditorServer: the HTTP server of editor_http_server.cpp behind its public class. A shared
// build loads that server, with cpp-httplib and OpenSSL, from the module beside this library
// when the first EditorServer is made (editor_server_backend.h).
#include "sqe/editor/editor_server.h"

#include <random>

#include "editor_server_backend.h"
#include "sqe/errors.h"

#ifdef SQE_EDITOR_HTTP_MODULE_FILE
#include <dlfcn.h>

#include <mutex>

#include "sqe/loadable_module.h"
#include "sqe/version.h"
#endif

namespace sqe::editor {
namespace {

#ifdef SQE_EDITOR_HTTP_MODULE_FILE
/// The address the module's folder is found from: this file's own.
const char kHere = 0;

const EditorHttpModule& http_module() {
  static std::mutex mutex;
  static const EditorHttpModule* module = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (module) return *module;
  std::string path, why;
  module = load_module_table<EditorHttpModule>(&kHere, SQE_EDITOR_HTTP_MODULE_FILE, RTLD_NOW | RTLD_LOCAL,
                                               "sqe_editor_http_module", kEditorHttpModuleLayout, SQE_VERSION_STRING,
                                               [](const EditorHttpModule& m) { return m.make != nullptr; }, path, why);
  if (!module) throw Error("the editor's web server is not available: its module " + why);
  return *module;
}

std::unique_ptr<EditorServerBackend> make_backend(EditorSession& session, EditorServerOptions options) {
  return http_module().make(session, std::move(options));
}
#else
std::unique_ptr<EditorServerBackend> make_backend(EditorSession& session, EditorServerOptions options) {
  return make_http_editor_server(session, std::move(options));
}
#endif

}  // namespace

std::string random_token(int bytes) {
  std::random_device device;
  std::string hex;
  static const char* digits = "0123456789abcdef";
  for (int i = 0; i < bytes; ++i) {
    const unsigned byte = device() & 0xffu;
    hex += digits[byte >> 4];
    hex += digits[byte & 15u];
  }
  return hex;
}

struct EditorServer::State {
  std::unique_ptr<EditorServerBackend> backend;
};

EditorServer::EditorServer(EditorSession& session, EditorServerOptions options)
    : state_(std::make_unique<State>(State{make_backend(session, std::move(options))})) {}

EditorServer::~EditorServer() = default;

int EditorServer::port() const { return state_->backend->port(); }
const std::string& EditorServer::token() const { return state_->backend->token(); }
std::string EditorServer::url() const { return state_->backend->url(); }
void EditorServer::run() { state_->backend->run(); }
void EditorServer::stop() { state_->backend->stop(); }

}  // namespace sqe::editor
