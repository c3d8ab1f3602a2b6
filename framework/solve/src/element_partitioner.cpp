#include "sqe/element_partitioner.h"

#include <map>
#include <mutex>

namespace sqe {
namespace {

std::mutex partitioners_mutex;

std::map<std::string, ElementPartitioner>& partitioners() {
  static std::map<std::string, ElementPartitioner> by_solver;
  return by_solver;
}

}  // namespace

void set_element_partitioner(const std::string& solver, ElementPartitioner partitioner) {
  const std::lock_guard<std::mutex> lock(partitioners_mutex);
  partitioners()[solver] = std::move(partitioner);
}

ElementPartitioner element_partitioner(const std::string& solver) {
  const std::lock_guard<std::mutex> lock(partitioners_mutex);
  const auto found = partitioners().find(solver);
  return found == partitioners().end() ? ElementPartitioner{} : found->second;
}

}  // namespace sqe
