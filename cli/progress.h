#pragma once
// Progress of long iterations on stderr, shown only on a terminal (never in pipes, logs or tests)
// and only once a run has taken over a second, so short runs print nothing extra.
#include <functional>
#include <string>

namespace sqe::cli {

/// A LocalGlobalOptions::on_iteration callback that redraws "STAGE: step k/CAP  objective E" on
/// stderr; empty (no callback) when stderr is not a terminal or the log level is above info.
std::function<void(int, double)> terminal_progress(const std::string& stage, int cap);

/// Ends the progress line (a newline) if one was drawn.
void end_terminal_progress();

}  // namespace sqe::cli
