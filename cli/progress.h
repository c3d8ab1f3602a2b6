#pragma once
// Progress of long iterations on stderr, and the --time-limit every long loop checks. On a
// terminal the progress line is redrawn in place once a run has taken over a second; elsewhere
// (a log, a pipe) one line is written every kProgressNoteSeconds, so a log shows a long run is
// alive and short runs print nothing extra.
#include <functional>
#include <limits>
#include <string>

namespace sqe::cli {

/// How often a run that is not on a terminal notes its progress, in seconds.
constexpr double kProgressNoteSeconds = 5.0;

/// What a progress call passes for a state whose objective was not evaluated.
constexpr double kUnknownObjective = std::numeric_limits<double>::quiet_NaN();

/// The wall-clock budget of this run, counted from now: after `seconds` (> 0) the next progress
/// call throws Error; 0 means no limit.
void set_time_limit(double seconds);

/// Throws Error "time limit of S s reached (--time-limit) in WHAT; no output was written" when
/// the budget of set_time_limit() is spent.
void check_time_limit(const std::string& what);

/// A LocalGlobalOptions::on_iteration callback (also called per flow step): checks the time
/// limit and shows "STAGE: step k/CAP  objective E  T s, R s left" on stderr (R: the steps left
/// at the mean pace so far; "at most R" when `tolerance_ends`, a tolerance may end the run before
/// CAP), redrawn on a terminal, a line every kProgressNoteSeconds elsewhere; nothing above the
/// info log level.
/// An objective of kUnknownObjective (NaN: a state not evaluated) is left out of the line.
std::function<void(int, double)> iteration_progress(const std::string& stage, int cap, bool tolerance_ends = false);

/// Ends the progress line (a newline) if one was drawn on a terminal.
void end_terminal_progress();

}  // namespace sqe::cli
