#pragma once
// What EditorServer (editor_server.cpp) forwards to: the HTTP server in the module
// libsqe_editor_http (editor_http_server.cpp), which a shared build loads when the first
// server is made, so that the editing session's users and the sqe program do not load
// cpp-httplib, OpenSSL and brotli. Private to sqe::editor.
#include <memory>
#include <string>

#include "sqe/editor/editor_server.h"

namespace sqe::editor {

class EditorServerBackend {
 public:
  virtual ~EditorServerBackend() = default;
  virtual int port() const = 0;
  virtual const std::string& token() const = 0;
  virtual std::string url() const = 0;
  virtual void run() = 0;
  virtual void stop() = 0;
};

/// The bound HTTP server of `session` (throws Error naming the address when it cannot bind).
std::unique_ptr<EditorServerBackend> make_http_editor_server(EditorSession& session, EditorServerOptions options);

/// The module's table, checked against the library that loads it (the same sqe version: the
/// classes above cross between the two).
struct EditorHttpModule {
  int layout;
  const char* version;
  std::unique_ptr<EditorServerBackend> (*make)(EditorSession& session, EditorServerOptions options);
};
constexpr int kEditorHttpModuleLayout = 1;

}  // namespace sqe::editor

/// The module's entry (shared builds).
extern "C" const sqe::editor::EditorHttpModule* sqe_editor_http_module();
