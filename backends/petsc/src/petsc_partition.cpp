// The petsc backend's element partitioner: PETSc's MatPartitioning on the elements' dual graph
// (PT-Scotch in Debian's PETSc, ParMETIS where present), computed on rank 0 and broadcast, so
// every process holds the same owners; Scotch runs on one thread (petsc_runtime.cpp), so a fixed P
// gives the same partition run to run.
#include <petscmat.h>

#include <string>
#include <vector>

#include "petsc_runtime.h"
#include "sqe/backends/petsc_solver.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

/// The partitioner type this PETSc has, best first; empty when it has none.
const char* partitioner_type() {
#if defined(PETSC_HAVE_PARMETIS)
  return MATPARTITIONINGPARMETIS;
#elif defined(PETSC_HAVE_PTSCOTCH)
  return MATPARTITIONINGPTSCOTCH;
#else
  return nullptr;
#endif
}

/// Owners of the graph's vertices in [0, parts), by MatPartitioning on this process alone.
std::vector<int> partition_here(const DualGraph& graph, int parts) {
  const PetscInt n = static_cast<PetscInt>(graph.vertices());
  // MatCreateMPIAdj takes the arrays (PetscMalloc'ed) and frees them with the matrix.
  PetscInt *rows = nullptr, *columns = nullptr;
  petsc_check(PetscMalloc1(n + 1, &rows), "PetscMalloc1");
  petsc_check(PetscMalloc1(static_cast<PetscInt>(graph.neighbours.size()), &columns), "PetscMalloc1");
  for (PetscInt i = 0; i <= n; ++i) rows[i] = static_cast<PetscInt>(graph.offsets[static_cast<size_t>(i)]);
  for (size_t k = 0; k < graph.neighbours.size(); ++k) columns[k] = static_cast<PetscInt>(graph.neighbours[k]);
  Mat adjacency = nullptr;
  MatPartitioning partitioning = nullptr;
  IS owners = nullptr;
  std::vector<int> owner(static_cast<size_t>(n));
  try {
    petsc_check(MatCreateMPIAdj(PETSC_COMM_SELF, n, n, rows, columns, nullptr, &adjacency), "MatCreateMPIAdj");
    petsc_check(MatPartitioningCreate(PETSC_COMM_SELF, &partitioning), "MatPartitioningCreate");
    petsc_check(MatPartitioningSetAdjacency(partitioning, adjacency), "MatPartitioningSetAdjacency");
    petsc_check(MatPartitioningSetNParts(partitioning, parts), "MatPartitioningSetNParts");
    petsc_check(MatPartitioningSetType(partitioning, partitioner_type()), "MatPartitioningSetType");
    petsc_check(MatPartitioningApply(partitioning, &owners), "MatPartitioningApply");
    const PetscInt* indices = nullptr;
    petsc_check(ISGetIndices(owners, &indices), "ISGetIndices");
    for (PetscInt i = 0; i < n; ++i) owner[static_cast<size_t>(i)] = static_cast<int>(indices[i]);
    petsc_check(ISRestoreIndices(owners, &indices), "ISRestoreIndices");
  } catch (...) {
    ISDestroy(&owners);
    MatPartitioningDestroy(&partitioning);
    if (adjacency) {
      MatDestroy(&adjacency);
    } else {
      PetscFree(rows);
      PetscFree(columns);
    }
    throw;
  }
  ISDestroy(&owners);
  MatPartitioningDestroy(&partitioning);
  MatDestroy(&adjacency);
  return owner;
}

std::vector<int> partition_on_rank_zero(const DualGraph& graph, int parts) {
  ensure_petsc_started();
  PetscMPIInt rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  std::vector<int> owner(static_cast<size_t>(graph.vertices()));
  std::string error;
  if (rank == 0) {
    try {
      owner = partition_here(graph, parts);
    } catch (const Error& e) {
      error = e.what();
    }
  }
  // Rank 0's outcome first, so that every process throws or none does.
  int failed = error.empty() ? 0 : 1;
  if (MPI_Bcast(&failed, 1, MPI_INT, 0, PETSC_COMM_WORLD) != MPI_SUCCESS)
    throw Error("petsc: MPI_Bcast of the partition's outcome failed");
  if (failed) throw Error(rank == 0 ? error : "petsc: the partition of the mesh failed on rank 0");
  if (MPI_Bcast(owner.data(), static_cast<int>(owner.size()), MPI_INT, 0, PETSC_COMM_WORLD) != MPI_SUCCESS)
    throw Error("petsc: MPI_Bcast of the partition failed");
  return owner;
}

}  // namespace

ElementPartitioner petsc_element_partitioner() {
  const char* type = partitioner_type();
  if (!type) return {};
  return {type, partition_on_rank_zero};
}

}  // namespace sqe
