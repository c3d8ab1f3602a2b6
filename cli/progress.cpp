#include "progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "sqe/errors.h"

namespace sqe::cli {
namespace {

using Clock = std::chrono::steady_clock;

bool progress_drawn = false;
double time_limit_seconds = 0;
Clock::time_point time_limit_start;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

void set_time_limit(double seconds) {
  time_limit_seconds = seconds;
  time_limit_start = Clock::now();
}

void check_time_limit(const std::string& what) {
  if (time_limit_seconds > 0 && seconds_since(time_limit_start) > time_limit_seconds)
    throw Error(fmt::format("time limit of {:g} s reached (--time-limit) in {}; no output was written",
                            time_limit_seconds, what));
}

std::function<void(int, double)> iteration_progress(const std::string& stage, int cap, bool tolerance_ends) {
  const bool terminal = isatty(STDERR_FILENO);
  const bool shown = spdlog::get_level() <= spdlog::level::info;
  const auto start = Clock::now();
  auto last_note = start;
  return [stage, cap, tolerance_ends, start, last_note, terminal, shown](int iteration, double objective) mutable {
    check_time_limit(fmt::format("{} step {}", stage, iteration));
    if (!shown || seconds_since(start) < 1.0) return;
    const double elapsed = seconds_since(start);
    // Steps so far at their mean pace: the cap is an upper bound when a tolerance ends the run.
    const double left = iteration > 0 ? elapsed / iteration * std::max(cap - iteration, 0) : 0.0;
    const std::string shown_objective = std::isnan(objective) ? "" : fmt::format("  objective {:.6g}", objective);
    if (terminal) {
      fmt::print(stderr, "\r{}: step {}/{}{}  {:.0f} s, {}{:.0f} s left   ", stage, iteration, cap, shown_objective,
                 elapsed, tolerance_ends ? "at most " : "", left);
      std::fflush(stderr);
      progress_drawn = true;
    } else if (seconds_since(last_note) >= kProgressNoteSeconds) {
      last_note = Clock::now();
      fmt::print(stderr, "{}: step {}/{}{}  ({:.0f} s, {}{:.0f} s left)\n", stage, iteration, cap, shown_objective,
                 elapsed, tolerance_ends ? "at most " : "", left);
      std::fflush(stderr);
    }
  };
}

void end_terminal_progress() {
  if (!progress_drawn) return;
  std::fputc('\n', stderr);
  progress_drawn = false;
}

}  // namespace sqe::cli
