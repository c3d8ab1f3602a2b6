#include "progress.h"

#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

namespace sqe::cli {
namespace {
bool progress_drawn = false;
}

std::function<void(int, double)> terminal_progress(const std::string& stage, int cap) {
  if (!isatty(STDERR_FILENO) || spdlog::get_level() > spdlog::level::info) return {};
  const auto start = std::chrono::steady_clock::now();
  return [stage, cap, start](int iteration, double objective) {
    if (std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) return;
    fmt::print(stderr, "\r{}: step {}/{}  objective {:.6g}   ", stage, iteration, cap, objective);
    std::fflush(stderr);
    progress_drawn = true;
  };
}

void end_terminal_progress() {
  if (!progress_drawn) return;
  std::fputc('\n', stderr);
  progress_drawn = false;
}

}  // namespace sqe::cli
