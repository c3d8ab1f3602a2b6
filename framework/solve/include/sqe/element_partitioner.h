#pragma once
// How a distributed solver splits a mesh's elements over its processes: a partitioner per
// registered solver name (the petsc backend registers PETSc's MatPartitioning); without one the
// program uses contiguous blocks of elements (contiguous_mesh_part).
#include <functional>
#include <string>
#include <vector>

#include "sqe/mesh_partition.h"

namespace sqe {

/// The owning process in [0, parts) of every element of the dual graph, the same on every process
/// (a collective call: every process of the solver calls it with the same graph). Throws Error
/// when the partitioner fails.
struct ElementPartitioner {
  std::string name;  // e.g. "ptscotch", for the run report
  std::function<std::vector<int>(const DualGraph& graph, int parts)> partition;
};

/// Declares `partitioner` for the registered solver `solver` (replacing any). Thread-safe.
void set_element_partitioner(const std::string& solver, ElementPartitioner partitioner);

/// The partitioner of `solver`, or one with an empty `partition` when it has none. Thread-safe.
ElementPartitioner element_partitioner(const std::string& solver);

}  // namespace sqe
