#pragma once
// The local web server of `sqe edit`: serves the editing page (three.js and the page's script are
// built into the program: it works offline) and its API over HTTP on 127.0.0.1. Every request
// carries the session's random token (query `token=` or header X-Sqe-Token), so another local
// user or a web page the user visits cannot drive it; the page that opened last is the one
// editing user (an older page's requests are refused). Requests are served one at a time; a drag
// arriving while an older one waits supersedes it, and stops a settle() in progress.
#include <functional>
#include <memory>
#include <string>

#include "sqe/editor/editor_session.h"

namespace sqe::editor {

struct EditorServerOptions {
  std::string host = "127.0.0.1";  ///< where to listen; another address is the user's explicit choice
  int port = 0;                    ///< 0: a free port
  std::string token;               ///< empty: 128 random bits as hex
  std::string mesh_path;           ///< the rest mesh's file: the saved run file names it
  std::string save_folder = ".";   ///< where Save writes
  std::string save_name = "edit";  ///< file names of Save: NAME_handles.txt, NAME_run.json, NAME.obj|.vtk, ...
  /// Runs `sqe deform --config RUN_FILE` (the program passes its own entry point): Save writes
  /// the run file and the handle file, then this writes the deformed mesh and its report. Empty:
  /// Save writes the run and handle files only. Throws sqe::Error with the run's message.
  std::function<void(const std::string& run_file)> reproduce;
};

class EditorServer {
 public:
  /// Binds now (throws Error naming the address when it cannot).
  EditorServer(EditorSession& session, EditorServerOptions options);
  ~EditorServer();
  EditorServer(const EditorServer&) = delete;
  EditorServer& operator=(const EditorServer&) = delete;

  int port() const;
  const std::string& token() const;
  /// http://HOST:PORT/?token=TOKEN
  std::string url() const;
  /// Serves until stop() or the page's Quit. Blocks.
  void run();
  /// Ends run() (from any thread, a signal handler excepted).
  void stop();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Random hex digits (`bytes` random bytes from std::random_device).
std::string random_token(int bytes = 16);

}  // namespace sqe::editor
